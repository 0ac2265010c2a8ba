<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="RRP manipulator with DC motors" instantiationToken="{adca2430-4b7a-a36b-dc12-93bd6e174259}" description="Revolute-revolute-prismatic (Stanford-type) arm driven by three DC motors, with rigid-body and armature disturbances, joint friction and an external interaction force (eqs. (1)-(2) and Section 4 of the paper)" author="fmu-barrier-control project" version="0.1.0" generationTool="model_description 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="fmu_plant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Calls that return fmi3Error or fmi3Fatal, with the reason"/>
    <Category name="logStatusWarning" description="Calls that return fmi3Warning, with the reason"/>
    <Category name="logEvents" description="Lifecycle: instantiation, initialization, modes, reset, termination, FMU states"/>
    <Category name="logAll" description="Every call"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.0001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="U" valueReference="1" description="armature voltage applied to motor" causality="input" variability="continuous" unit="V" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="f_ext" valueReference="2" description="external generalized force at the joint, positive along the joint: M qdd + C qd + G = KN I - d_r - f + f_ext (units per joint: N.m, N.m, N)" causality="input" variability="continuous" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q" valueReference="3" description="joint position (units per joint: rad, rad, m)" causality="output" variability="continuous">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qd" valueReference="4" description="joint velocity (units per joint: rad/s, rad/s, m/s)" causality="output" variability="continuous">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="I" valueReference="5" description="armature current" causality="output" variability="continuous" unit="A">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau" valueReference="6" description="motor torque (force for joint 3) KN I (units per joint: N.m, N.m, N)" causality="output" variability="continuous">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="m1" valueReference="7" description="mass of link 1 (vertical column; does not enter M, C, G)" causality="parameter" variability="fixed" unit="kg" min="0.0" start="2.0"/>
    <Float64 name="m2" valueReference="8" description="mass of link 2 (uniform thin rod)" causality="parameter" variability="fixed" unit="kg" min="0.0" start="1.0"/>
    <Float64 name="m3" valueReference="9" description="mass of the slider (point mass at r = L2 + q3)" causality="parameter" variability="fixed" unit="kg" min="0.0" start="0.2"/>
    <Float64 name="L1" valueReference="10" description="height of link 1 (does not enter M, C, G)" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.35"/>
    <Float64 name="L2" valueReference="11" description="length of link 2" causality="parameter" variability="fixed" unit="m" min="0.0" start="0.32"/>
    <Float64 name="g" valueReference="12" description="gravitational acceleration" causality="parameter" variability="fixed" unit="m/s2" min="0.0" start="9.81"/>
    <Float64 name="R" valueReference="13" description="armature resistance" causality="parameter" variability="fixed" unit="Ohm" min="0.0" start="1.6 1.6 1.6">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="La" valueReference="14" description="armature inductance" causality="parameter" variability="fixed" unit="H" min="0.0" start="0.0048 0.0048 0.0048">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Ke" valueReference="15" description="back-EMF constant (units per joint: V.s/rad, V.s/rad, V.s/m)" causality="parameter" variability="fixed" min="0.0" start="0.19 0.19 0.19">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="KN" valueReference="16" description="torque constant, tau = KN I (units per joint: N.m/A, N.m/A, N/A)" causality="parameter" variability="fixed" min="0.0" start="30.0 30.0 30.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q0" valueReference="17" description="initial joint position (units per joint: rad, rad, m)" causality="parameter" variability="fixed" start="-1.8 0.8 -0.6">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qd0" valueReference="18" description="initial joint velocity (units per joint: rad/s, rad/s, m/s)" causality="parameter" variability="fixed" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="I0" valueReference="19" description="initial armature current" causality="parameter" variability="fixed" unit="A" start="0.1 0.1 0.1">
      <Dimension start="3"/>
    </Float64>
    <Boolean name="enable_dr" valueReference="20" description="rigid-body disturbance d_r = [2 sin t, 3 |q|, 6 |qd|] on" causality="parameter" variability="fixed" start="true"/>
    <Boolean name="enable_da" valueReference="21" description="armature disturbance d_a = [exp(-2t), 0.2 sin t, 0.5 exp(-5t)] on" causality="parameter" variability="fixed" start="true"/>
    <Boolean name="enable_f" valueReference="22" description="joint friction f = [2 sin q1, 2 cos q2, sin q3] on" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="rtol" valueReference="23" description="relative tolerance of the plant integrator&apos;s local error (1e-14 to 1e-2)" causality="parameter" variability="fixed" unit="1" min="1e-14" max="0.01" start="1e-10"/>
    <Float64 name="atol" valueReference="24" description="absolute tolerance of the plant integrator&apos;s local error, in the state&apos;s units" causality="parameter" variability="fixed" min="0.0" start="1e-10"/>
    <Float64 name="max_substep" valueReference="25" description="largest integrator sub-step" causality="parameter" variability="fixed" unit="s" min="0.0" start="0.001"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <InitialUnknown valueReference="3" dependencies="17"/>
    <InitialUnknown valueReference="4" dependencies="18"/>
    <InitialUnknown valueReference="5" dependencies="19"/>
    <InitialUnknown valueReference="6" dependencies="16 19"/>
  </ModelStructure>
</fmiModelDescription>
