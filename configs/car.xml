<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE roombot_config PUBLIC "-//Roombots Studio//DTD Roombot Config 1//EN" "roombot_config.dtd">
<!-- A car-like robot (report 3.1.2, [Le08]): a body module lying flat with four wheel modules
     on its sides; each wheel module turns its outer half about its long axis (J1). Wheel
     neurons on one side are reversed; open parameters: wheel amplitude, frequency, and the
     front-hind phase bias. -->
<roombot_config version="1" name="car">
  <module_tree>
    <cpg model="phase">
      <param name="a_r" value="20"/>
      <param name="a_x" value="20"/>
    </cpg>
    <module id="body">
      <pose x="0" y="0" z="0.056" roll="0" pitch="0" yaw="0"/>
      <joints j0="0" j1="0" j2="0"/>
      <module id="wheel_lf">
        <connection parent_face="A-y" face="A-x" rotation="0"/>
        <joints j0="0" j1="0" j2="0"/>
        <neuron_list>
          <neuron id="wheel_lf.j1" joint="1" sign="1" servo_offset="0">
            <param name="amplitude" value="90" open="true" min="0" max="180" share="wheel_amplitude"/>
            <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
            <param name="offset" value="0"/>
          </neuron>
        </neuron_list>
      </module>
      <module id="wheel_rf">
        <connection parent_face="A+y" face="A-x" rotation="0"/>
        <joints j0="0" j1="0" j2="0"/>
        <neuron_list>
          <neuron id="wheel_rf.j1" joint="1" sign="-1" servo_offset="0">
            <param name="amplitude" value="90" open="true" min="0" max="180" share="wheel_amplitude"/>
            <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
            <param name="offset" value="0"/>
            <link from="wheel_lf.j1">
              <param name="phase_bias" value="0"/>
              <param name="weight" value="1"/>
            </link>
          </neuron>
        </neuron_list>
      </module>
      <module id="wheel_lh">
        <connection parent_face="B-y" face="A-x" rotation="0"/>
        <joints j0="0" j1="0" j2="0"/>
        <neuron_list>
          <neuron id="wheel_lh.j1" joint="1" sign="1" servo_offset="0">
            <param name="amplitude" value="90" open="true" min="0" max="180" share="wheel_amplitude"/>
            <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
            <param name="offset" value="0"/>
            <link from="wheel_lf.j1">
              <param name="phase_bias" value="90" open="true" min="-180" max="180" share="front_hind_bias"/>
              <param name="weight" value="1"/>
            </link>
          </neuron>
        </neuron_list>
      </module>
      <module id="wheel_rh">
        <connection parent_face="B+y" face="A-x" rotation="0"/>
        <joints j0="0" j1="0" j2="0"/>
        <neuron_list>
          <neuron id="wheel_rh.j1" joint="1" sign="-1" servo_offset="0">
            <param name="amplitude" value="90" open="true" min="0" max="180" share="wheel_amplitude"/>
            <param name="frequency" value="0.5" open="true" min="0.1" max="1" share="frequency"/>
            <param name="offset" value="0"/>
            <link from="wheel_lf.j1">
              <param name="phase_bias" value="90" open="true" min="-180" max="180" share="front_hind_bias"/>
              <param name="weight" value="1"/>
            </link>
          </neuron>
        </neuron_list>
      </module>
    </module>
  </module_tree>
  <parameter>
    <simulation duration="30" time_step="0.001" control_step="0.01" settle_time="0" gravity="9.81" friction="1" solver="quickstep" solver_iterations="40" idle_joints="servo" contact_stiffness="100000" contact_damping="750" trials="1"/>
    <servo controller="p" kp="10" ki="0" kd="0" max_speed="2.618" max_torque="5"/>
  </parameter>
  <optimizer algorithm="pso" seed="1" iterations="30"/>
</roombot_config>
