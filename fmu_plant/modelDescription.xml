<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="RRP manipulator with DC motors" guid="{80cdeebe-c748-723c-f258-8245d5a1c387}" description="Revolute-revolute-prismatic (Stanford-type) arm driven by three DC motors, with rigid-body and armature disturbances, joint friction and an external interaction force (eqs. (1)-(2) and Section 4 of the paper)" author="fmu-barrier-control project" version="0.1.0" generationTool="model_description 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="fmu_plant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="H">
      <BaseUnit kg="1" m="2" s="-2" A="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/A">
      <BaseUnit kg="1" m="2" s="-2" A="-1"/>
    </Unit>
    <Unit name="N/A">
      <BaseUnit kg="1" m="1" s="-2" A="-1"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="V.s/m">
      <BaseUnit kg="1" m="1" s="-2" A="-1"/>
    </Unit>
    <Unit name="V.s/rad">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Calls that return fmi2Error or fmi2Fatal, with the reason"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning, with the reason"/>
    <Category name="logEvents" description="Lifecycle: instantiation, initialization, reset, termination, FMU states"/>
    <Category name="logAll" description="Every call"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.0001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="U[1]" valueReference="0" description="armature voltage applied to motor, joint 1" causality="input" variability="continuous">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="U[2]" valueReference="1" description="armature voltage applied to motor, joint 2" causality="input" variability="continuous">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="U[3]" valueReference="2" description="armature voltage applied to motor, joint 3" causality="input" variability="continuous">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="f_ext[1]" valueReference="3" description="external generalized force at the joint, positive along the joint: M qdd + C qd + G = KN I - d_r - f + f_ext, joint 1" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="f_ext[2]" valueReference="4" description="external generalized force at the joint, positive along the joint: M qdd + C qd + G = KN I - d_r - f + f_ext, joint 2" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="f_ext[3]" valueReference="5" description="external generalized force at the joint, positive along the joint: M qdd + C qd + G = KN I - d_r - f + f_ext, joint 3" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="q[1]" valueReference="6" description="joint position, joint 1" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="q[2]" valueReference="7" description="joint position, joint 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="q[3]" valueReference="8" description="joint position, joint 3" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="qd[1]" valueReference="9" description="joint velocity, joint 1" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="qd[2]" valueReference="10" description="joint velocity, joint 2" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="qd[3]" valueReference="11" description="joint velocity, joint 3" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="I[1]" valueReference="12" description="armature current, joint 1" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="I[2]" valueReference="13" description="armature current, joint 2" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="I[3]" valueReference="14" description="armature current, joint 3" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="tau[1]" valueReference="15" description="motor torque (force for joint 3) KN I, joint 1" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="tau[2]" valueReference="16" description="motor torque (force for joint 3) KN I, joint 2" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="tau[3]" valueReference="17" description="motor torque (force for joint 3) KN I, joint 3" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="m1" valueReference="18" description="mass of link 1 (vertical column; does not enter M, C, G)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="m2" valueReference="19" description="mass of link 2 (uniform thin rod)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="m3" valueReference="20" description="mass of the slider (point mass at r = L2 + q3)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="L1" valueReference="21" description="height of link 1 (does not enter M, C, G)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.35"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="L2" valueReference="22" description="length of link 2" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.32"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="g" valueReference="23" description="gravitational acceleration" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0.0" start="9.81"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="R[1]" valueReference="24" description="armature resistance, joint 1" causality="parameter" variability="fixed">
      <Real unit="Ohm" min="0.0" start="1.6"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="R[2]" valueReference="25" description="armature resistance, joint 2" causality="parameter" variability="fixed">
      <Real unit="Ohm" min="0.0" start="1.6"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="R[3]" valueReference="26" description="armature resistance, joint 3" causality="parameter" variability="fixed">
      <Real unit="Ohm" min="0.0" start="1.6"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="La[1]" valueReference="27" description="armature inductance, joint 1" causality="parameter" variability="fixed">
      <Real unit="H" min="0.0" start="0.0048"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="La[2]" valueReference="28" description="armature inductance, joint 2" causality="parameter" variability="fixed">
      <Real unit="H" min="0.0" start="0.0048"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="La[3]" valueReference="29" description="armature inductance, joint 3" causality="parameter" variability="fixed">
      <Real unit="H" min="0.0" start="0.0048"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="Ke[1]" valueReference="30" description="back-EMF constant, joint 1" causality="parameter" variability="fixed">
      <Real unit="V.s/rad" min="0.0" start="0.19"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="Ke[2]" valueReference="31" description="back-EMF constant, joint 2" causality="parameter" variability="fixed">
      <Real unit="V.s/rad" min="0.0" start="0.19"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="Ke[3]" valueReference="32" description="back-EMF constant, joint 3" causality="parameter" variability="fixed">
      <Real unit="V.s/m" min="0.0" start="0.19"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="KN[1]" valueReference="33" description="torque constant, tau = KN I, joint 1" causality="parameter" variability="fixed">
      <Real unit="N.m/A" min="0.0" start="30.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="KN[2]" valueReference="34" description="torque constant, tau = KN I, joint 2" causality="parameter" variability="fixed">
      <Real unit="N.m/A" min="0.0" start="30.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="KN[3]" valueReference="35" description="torque constant, tau = KN I, joint 3" causality="parameter" variability="fixed">
      <Real unit="N/A" min="0.0" start="30.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="q0[1]" valueReference="36" description="initial joint position, joint 1" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.8"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="q0[2]" valueReference="37" description="initial joint position, joint 2" causality="parameter" variability="fixed">
      <Real unit="rad" min="-1.5707953267948966" max="1.5707953267948966" start="0.8"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="q0[3]" valueReference="38" description="initial joint position, joint 3" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.6"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="qd0[1]" valueReference="39" description="initial joint velocity, joint 1" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="qd0[2]" valueReference="40" description="initial joint velocity, joint 2" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="qd0[3]" valueReference="41" description="initial joint velocity, joint 3" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="I0[1]" valueReference="42" description="initial armature current, joint 1" causality="parameter" variability="fixed">
      <Real unit="A" start="0.1"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="I0[2]" valueReference="43" description="initial armature current, joint 2" causality="parameter" variability="fixed">
      <Real unit="A" start="0.1"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="I0[3]" valueReference="44" description="initial armature current, joint 3" causality="parameter" variability="fixed">
      <Real unit="A" start="0.1"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="enable_dr" valueReference="0" description="rigid-body disturbance d_r = [2 sin t, 3 |q|, 6 |qd|] on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="enable_da" valueReference="1" description="armature disturbance d_a = [exp(-2t), 0.2 sin t, 0.5 exp(-5t)] on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="enable_f" valueReference="2" description="joint friction f = [2 sin q1, 2 cos q2, sin q3] on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="rtol" valueReference="45" description="relative tolerance of the plant integrator&apos;s local error (1e-14 to 1e-2)" causality="parameter" variability="fixed">
      <Real unit="1" min="1e-14" max="0.01" start="1e-10"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="atol" valueReference="46" description="absolute tolerance of the plant integrator&apos;s local error, in the state&apos;s units" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="1e-10"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="max_substep" valueReference="47" description="largest integrator sub-step" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="0.001"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7" dependencies="37"/>
      <Unknown index="8" dependencies="38"/>
      <Unknown index="9" dependencies="39"/>
      <Unknown index="10" dependencies="40"/>
      <Unknown index="11" dependencies="41"/>
      <Unknown index="12" dependencies="42"/>
      <Unknown index="13" dependencies="43"/>
      <Unknown index="14" dependencies="44"/>
      <Unknown index="15" dependencies="45"/>
      <Unknown index="16" dependencies="34 43"/>
      <Unknown index="17" dependencies="35 44"/>
      <Unknown index="18" dependencies="36 45"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
