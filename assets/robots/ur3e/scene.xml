<mujoco model="ur3e scene">
  <!-- The UR3e on a table: the base is the world origin, the table top the plane z = 0. -->
  <include file="ur3e.xml"/>
  <statistic center="0 0.3 0.2" extent="1.2"/>
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.1 0.1 0.1" specular="0 0 0"/>
    <global azimuth="120" elevation="-20" offwidth="1280" offheight="720"/>
  </visual>
  <worldbody>
    <light name="top" pos="0 0 2" dir="0 0 -1" type="directional"/>
    <geom name="floor" pos="0 0 -0.75" size="0 0 0.05" type="plane" rgba="0.2 0.3 0.4 1"/>
    <geom name="tabletop" type="box" size="0.6 0.6 0.015" pos="0 0.3 -0.015"
        rgba="0.55 0.42 0.3 1"/>
  </worldbody>
</mujoco>
