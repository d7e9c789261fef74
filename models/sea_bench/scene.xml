<mujoco model="sea_bench_scene">
  <include file="sea_bench.xml" />
  <compiler angle="radian" />
  <statistic extent="0.4" center="0 0 0" />
  <visual>
    <global azimuth="-90" elevation="-15" offwidth="1280" offheight="720" />
    <headlight ambient="0.3 0.3 0.3" diffuse="0.6 0.6 0.6" specular="0 0 0" />
    <rgba haze="0.15 0.25 0.35 1" />
  </visual>
  <asset>
    <texture type="skybox" name="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072" />
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300" />
    <material name="groundplane" texture="groundplane" texrepeat="5 5" texuniform="true" reflectance="0.2" />
  </asset>
  <worldbody>
    <geom name="floor" size="0 0 0.05" pos="0 0 -0.05" type="plane" contype="0" conaffinity="0" material="groundplane" />
    <camera name="side" xyaxes="1 0 0 0 0.16 1" pos="0.05 -0.75 0.12" />
    <camera name="top" xyaxes="1 0 0 0 1 0" pos="0.05 0 0.7" />
    <light name="key" pos="0 -0.5 1" dir="0 0.5 -1" type="directional" />
  </worldbody>
</mujoco>
