<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE roombot_config PUBLIC "-//Roombots Studio//DTD Roombot Config 1//EN" "roombot_config.dtd">
<!-- A hexapod: three body modules in a row with six leg modules, one on each side of the
     front, middle and hind cubes. One neuron per leg (its J0, next to the body) in a tripod
     gait: legs alternate in two groups of three. Open parameters: leg amplitude and offset
     (shared by all legs), frequency, and the phase bias between the two tripods. Simulated
     with 160 solver iterations: the convergence study (sim_convergence) finds the default 40
     twice too far for this many legs on the ground. -->
<roombot_config version="1" name="hexapod">
  <module_tree>
    <cpg model="phase">
      <param name="a_r" value="20"/>
      <param name="a_x" value="20"/>
    </cpg>
    <module id="b0">
      <pose x="0" y="0" z="0.056" roll="0" pitch="0" yaw="0"/>
      <joints j0="0" j1="0" j2="0"/>
      <module id="b1">
        <connection parent_face="B+x" face="A-x" rotation="0"/>
        <joints j0="0" j1="0" j2="0"/>
        <module id="b2">
          <connection parent_face="B+x" face="A-x" rotation="0"/>
          <joints j0="0" j1="0" j2="0"/>
          <module id="l3">
            <connection parent_face="B-y" face="A-x" rotation="0"/>
            <joints j0="0" j1="0" j2="0"/>
            <neuron_list>
              <neuron id="l3.j0" joint="0" sign="1" servo_offset="0">
                <param name="amplitude" value="30" open="true" min="0" max="60" share="leg_amplitude"/>
                <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
                <param name="offset" value="0" open="true" min="-45" max="45" share="leg_offset"/>
                <link from="l1.j0">
                  <param name="phase_bias" value="0"/>
                  <param name="weight" value="1"/>
                </link>
              </neuron>
            </neuron_list>
          </module>
          <module id="r3">
            <connection parent_face="B+y" face="A-x" rotation="0"/>
            <joints j0="0" j1="0" j2="0"/>
            <neuron_list>
              <neuron id="r3.j0" joint="0" sign="-1" servo_offset="0">
                <param name="amplitude" value="30" open="true" min="0" max="60" share="leg_amplitude"/>
                <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
                <param name="offset" value="0" open="true" min="-45" max="45" share="leg_offset"/>
                <link from="l1.j0">
                  <param name="phase_bias" value="180" open="true" min="0" max="360" share="tripod_bias"/>
                  <param name="weight" value="1"/>
                </link>
              </neuron>
            </neuron_list>
          </module>
        </module>
        <module id="l2">
          <connection parent_face="B-y" face="A-x" rotation="0"/>
          <joints j0="0" j1="0" j2="0"/>
          <neuron_list>
            <neuron id="l2.j0" joint="0" sign="1" servo_offset="0">
              <param name="amplitude" value="30" open="true" min="0" max="60" share="leg_amplitude"/>
              <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
              <param name="offset" value="0" open="true" min="-45" max="45" share="leg_offset"/>
              <link from="l1.j0">
                <param name="phase_bias" value="180" open="true" min="0" max="360" share="tripod_bias"/>
                <param name="weight" value="1"/>
              </link>
            </neuron>
          </neuron_list>
        </module>
        <module id="r2">
          <connection parent_face="B+y" face="A-x" rotation="0"/>
          <joints j0="0" j1="0" j2="0"/>
          <neuron_list>
            <neuron id="r2.j0" joint="0" sign="-1" servo_offset="0">
              <param name="amplitude" value="30" open="true" min="0" max="60" share="leg_amplitude"/>
              <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
              <param name="offset" value="0" open="true" min="-45" max="45" share="leg_offset"/>
              <link from="l1.j0">
                <param name="phase_bias" value="0"/>
                <param name="weight" value="1"/>
              </link>
            </neuron>
          </neuron_list>
        </module>
      </module>
      <module id="l1">
        <connection parent_face="A-y" face="A-x" rotation="0"/>
        <joints j0="0" j1="0" j2="0"/>
        <neuron_list>
          <neuron id="l1.j0" joint="0" sign="1" servo_offset="0">
            <param name="amplitude" value="30" open="true" min="0" max="60" share="leg_amplitude"/>
            <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
            <param name="offset" value="0" open="true" min="-45" max="45" share="leg_offset"/>
          </neuron>
        </neuron_list>
      </module>
      <module id="r1">
        <connection parent_face="A+y" face="A-x" rotation="0"/>
        <joints j0="0" j1="0" j2="0"/>
        <neuron_list>
          <neuron id="r1.j0" joint="0" sign="-1" servo_offset="0">
            <param name="amplitude" value="30" open="true" min="0" max="60" share="leg_amplitude"/>
            <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
            <param name="offset" value="0" open="true" min="-45" max="45" share="leg_offset"/>
            <link from="l1.j0">
              <param name="phase_bias" value="180" open="true" min="0" max="360" share="tripod_bias"/>
              <param name="weight" value="1"/>
            </link>
          </neuron>
        </neuron_list>
      </module>
    </module>
  </module_tree>
  <parameter>
    <simulation duration="30" time_step="0.001" control_step="0.01" settle_time="0" gravity="9.81" friction="1" solver="quickstep" solver_iterations="160" idle_joints="servo" contact_stiffness="100000" contact_damping="750" trials="1"/>
    <servo controller="p" kp="10" ki="0" kd="0" max_speed="2.618" max_torque="5"/>
  </parameter>
  <optimizer algorithm="pso" seed="1" iterations="30"/>
</roombot_config>
