<!-- A 6-joint test arm (a UR-like layout: z y y z y z), torque-controlled, for the tests
     that a user's MJCF robot runs through the same scene assembly and arm controller. -->
<mujoco model="arm6">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="j"><joint type="hinge" damping="0.5" armature="0.1" range="-3 3"/></default>
    <default class="link"><geom type="capsule" size="0.04" contype="1" conaffinity="0" mass="0"/></default>
  </default>
  <worldbody>
    <body name="base" pos="0 0 0">
      <geom class="link" type="cylinder" size="0.06 0.05" pos="0 0 0.05"/>
      <body name="shoulder" pos="0 0 0.15">
        <joint name="j1" class="j" axis="0 0 1"/>
        <inertial pos="0 0 0" mass="3.7" diaginertia="0.01 0.01 0.007"/>
        <body name="upper" pos="0 0.12 0">
          <joint name="j2" class="j" axis="0 1 0"/>
          <inertial pos="0 0 0.2" mass="8.4" diaginertia="0.13 0.13 0.015"/>
          <geom class="link" fromto="0 0 0 0 0 0.42"/>
          <body name="fore" pos="0 -0.1 0.42">
            <joint name="j3" class="j" axis="0 1 0"/>
            <inertial pos="0 0 0.18" mass="2.3" diaginertia="0.03 0.03 0.004"/>
            <geom class="link" fromto="0 0 0 0 0 0.39"/>
            <body name="wrist1" pos="0 0.09 0.39">
              <joint name="j4" class="j" axis="0 0 1"/>
              <inertial pos="0 0 0" mass="1.2" diaginertia="0.002 0.002 0.002"/>
              <body name="wrist2" pos="0 0 0.09">
                <joint name="j5" class="j" axis="0 1 0"/>
                <inertial pos="0 0 0" mass="1.2" diaginertia="0.002 0.002 0.002"/>
                <body name="wrist3" pos="0 0 0.08">
                  <joint name="j6" class="j" axis="0 0 1"/>
                  <inertial pos="0 0 0" mass="0.25" diaginertia="2e-4 2e-4 2e-4"/>
                  <body name="tool0" pos="0 0 0.03"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="m1" joint="j1" ctrlrange="-150 150"/>
    <motor name="m2" joint="j2" ctrlrange="-150 150"/>
    <motor name="m3" joint="j3" ctrlrange="-150 150"/>
    <motor name="m4" joint="j4" ctrlrange="-28 28"/>
    <motor name="m5" joint="j5" ctrlrange="-28 28"/>
    <motor name="m6" joint="j6" ctrlrange="-28 28"/>
  </actuator>
</mujoco>
