<mujoco model="sea_bench_scene">
  <include file="sea_bench.xml"/>

  <statistic center="0 0 0" extent="0.4"/>

  <visual>
    <!-- Offscreen buffer for headless video up to 1280x720. -->
    <global offwidth="1280" offheight="720" azimuth="-90" elevation="-15"/>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <rgba haze="0.15 0.25 0.35 1"/>
  </visual>

  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072"/>
    <texture name="groundplane" type="2d" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3"
             markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5" reflectance="0.2"/>
  </asset>

  <worldbody>
    <light name="key" pos="0 -0.5 1.0" dir="0 0.5 -1" directional="true"/>
    <geom name="floor" pos="0 0 -0.05" size="0 0 0.05" type="plane" material="groundplane" contype="0" conaffinity="0"/>
    <camera name="side" pos="0.05 -0.75 0.12" xyaxes="1 0 0 0 0.16 1"/>
    <camera name="top" pos="0.05 0 0.7" xyaxes="1 0 0 0 1 0"/>
  </worldbody>

  <keyframe>
    <key name="home" qpos="0 0 0"/>
  </keyframe>
</mujoco>
