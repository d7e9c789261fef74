<mujoco model="exo_scene">
  <include file="exo.xml" />
  <compiler angle="radian" />
  <statistic extent="1.2" center="0 0 0.6" />
  <visual>
    <global azimuth="-90" elevation="-10" offwidth="1280" offheight="720" />
    <headlight ambient="0.3 0.3 0.3" diffuse="0.6 0.6 0.6" specular="0 0 0" />
  </visual>
  <asset>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300" />
    <material name="groundplane" texture="groundplane" texrepeat="5 5" texuniform="true" reflectance="0.2" />
  </asset>
  <worldbody>
    <geom name="floor" size="0 0 0.05" type="plane" conaffinity="2" material="groundplane" />
    <camera name="side" xyaxes="1 0 0 0 0.1 1" pos="0.2 -2.6 0.7" />
    <camera name="front" xyaxes="0 1 0 -0.2 0 1" pos="2.4 0 0.8" />
    <light name="key" pos="0 -2 3" dir="0 1 -1.5" type="directional" />
  </worldbody>
</mujoco>
