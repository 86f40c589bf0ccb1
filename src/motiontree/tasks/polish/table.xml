<!-- The polishing task's environment: a table whose top is the surface to polish.
     Its top is stiff (a 2 ms contact time constant, critically damped) with a polishing
     compound's friction (0.3). The pad (pad.xml) is the soft side of the contact; even so
     the sliding press micro-bounces at the control rate, which is why the tree reads the
     tick mean of the force (docs/tasks.md, "Signals"). -->
<mujoco model="polish_table">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast" cone="elliptic" impratio="10"/>
  <default>
    <default class="table">
      <geom contype="0" conaffinity="1" friction="0.3 0.005 0.0001" solref="0.002 1"
            solimp="0.95 0.99 0.0005" rgba="0.55 0.45 0.35 1"/>
    </default>
  </default>
  <worldbody>
    <light pos="0.5 0 2" dir="0 0 -1"/>
    <body name="table" pos="0.55 0 0.20">
      <geom name="top" class="table" type="box" size="0.25 0.20 0.02" pos="0 0 -0.02"/>
      <geom name="leg" class="table" type="box" size="0.05 0.05 0.09" pos="0 0 -0.13"/>
      <!-- the centre of the area to polish, on the top surface -->
      <site name="surface" pos="0 0 0" size="0.004" rgba="0 1 0 1"/>
    </body>
  </worldbody>
</mujoco>
