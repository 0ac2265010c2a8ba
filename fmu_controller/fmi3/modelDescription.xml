<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Neural adaptive barrier controller" instantiationToken="{8d71ad9d-a670-83e7-57d0-720486a407d4}" description="Neural adaptive tracking controller with tangent-type time-varying barrier Lyapunov functions, RBF networks and smooth input saturation for a 3-joint RRP arm driven by DC motors, eqs. (5)-(24) and (33) of the paper" author="fmu-barrier-control project" version="0.1.0" generationTool="model_description 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="fmu_controller" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="true" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="AdaptationMethod" description="how the adaptive states of eq. (24) advance over a step with the inputs held">
      <Item name="exact_hold" value="0" description="exact solution of the held-input dynamics"/>
      <Item name="euler" value="1" description="one explicit Euler step at the step&apos;s start"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Calls that return fmi3Error or fmi3Fatal, with the reason"/>
    <Category name="logStatusWarning" description="Calls that return fmi3Warning, with the reason"/>
    <Category name="logEvents" description="Lifecycle: instantiation, initialization, modes, reset, termination, FMU states"/>
    <Category name="logAll" description="Every call"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.0001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="q" valueReference="1" description="measured joint position (units per joint: rad, rad, m)" causality="input" variability="continuous" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qd" valueReference="2" description="measured joint velocity (units per joint: rad/s, rad/s, m/s)" causality="input" variability="continuous" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="I" valueReference="3" description="measured armature current" causality="input" variability="continuous" unit="A" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="ref_x_d" valueReference="4" description="external reference x_d (read when external_reference) (units per joint: rad, rad, m)" causality="input" variability="continuous" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="ref_x_d_dot" valueReference="5" description="time derivative of the external reference (units per joint: rad/s, rad/s, m/s)" causality="input" variability="continuous" start="2.0 0.5 0.2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="ref_k_upper" valueReference="6" description="external upper bound (read when external_reference) (units per joint: rad, rad, m)" causality="input" variability="continuous" start="0.2 1.0 0.2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="ref_k_lower" valueReference="7" description="external lower bound (read when external_reference) (units per joint: rad, rad, m)" causality="input" variability="continuous" start="-2.0 -0.2 -0.8">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="ref_k_upper_dot" valueReference="8" description="time derivative of the external upper bound (units per joint: rad/s, rad/s, m/s)" causality="input" variability="continuous" start="2.0 -0.30000000000000004 0.2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="ref_k_lower_dot" valueReference="9" description="time derivative of the external lower bound (units per joint: rad/s, rad/s, m/s)" causality="input" variability="continuous" start="3.8 0.5 0.8">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="U" valueReference="10" description="saturated armature voltage command U = u_M tanh(u/u_M), eq. (21)" causality="output" variability="continuous" unit="V">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="u" valueReference="11" description="unsaturated voltage command u, eq. (20)" causality="output" variability="continuous" unit="V">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau_d" valueReference="12" description="desired current tau_d, eq. (16)" causality="output" variability="continuous" unit="A">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="T_d" valueReference="13" description="saturated desired current T_d = tau_M tanh(tau_d/tau_M), eq. (17)" causality="output" variability="continuous" unit="A">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="e3" valueReference="14" description="current error e3 = I - T_d" causality="output" variability="continuous" unit="A">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="x_d" valueReference="15" description="reference in use (units per joint: rad, rad, m)" causality="output" variability="continuous">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="k_upper" valueReference="16" description="upper bound in use, eq. (33) (units per joint: rad, rad, m)" causality="output" variability="continuous">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="k_lower" valueReference="17" description="lower bound in use, eq. (33) (units per joint: rad, rad, m)" causality="output" variability="continuous">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="e1" valueReference="18" description="position error e1 = q - x_d (units per joint: rad, rad, m)" causality="output" variability="continuous">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="e2" valueReference="19" description="velocity error e2 = qd - alpha (units per joint: rad/s, rad/s, m/s)" causality="output" variability="continuous">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="xi" valueReference="20" description="barrier coordinate xi = e1/k_b, eq. (6); the constraint is abs(xi) &lt; 1" causality="output" variability="continuous" unit="1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="alpha" valueReference="21" description="virtual velocity alpha, eq. (10) (units per joint: rad/s, rad/s, m/s)" causality="output" variability="continuous">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="W1_norm" valueReference="22" description="Frobenius norm of the NN weights W1_hat (l x n)" causality="output" variability="continuous"/>
    <Float64 name="W2_norm" valueReference="23" description="Frobenius norm of the NN weights W2_hat (l x n)" causality="output" variability="continuous"/>
    <Float64 name="W1" valueReference="24" description="NN weights W1_hat of eq. (17): row j is RBF node j, column i joint i" causality="output" variability="continuous">
      <Dimension start="10"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="W2" valueReference="25" description="NN weights W2_hat of eq. (21): row j is RBF node j, column i joint i" causality="output" variability="continuous">
      <Dimension start="10"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Dr_hat" valueReference="26" description="disturbance-bound estimate D_r_hat" causality="output" variability="continuous">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Da_hat" valueReference="27" description="disturbance-bound estimate D_a_hat" causality="output" variability="continuous">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="k1" valueReference="28" description="position-error gain k1, eq. (10)" causality="parameter" variability="tunable" unit="1/s" min="0.0" start="3.0 3.0 3.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="k2" valueReference="29" description="velocity-error gain k2, eq. (16)" causality="parameter" variability="tunable" min="0.0" start="1.0 1.0 1.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="k3" valueReference="30" description="current-error gain k3, eq. (20)" causality="parameter" variability="tunable" min="0.0" start="1.0 1.0 1.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="f_bar" valueReference="31" description="friction bound f_bar, eq. (16) (units per joint: N.m, N.m, N)" causality="parameter" variability="tunable" min="0.0" start="2.0 2.0 1.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau_M" valueReference="32" description="limit of the desired current T_d" causality="parameter" variability="tunable" unit="A" min="0.0" start="30.0 30.0 20.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="u_M" valueReference="33" description="limit of the voltage U" causality="parameter" variability="tunable" unit="V" min="0.0" start="30.0 30.0 20.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Gamma1" valueReference="34" description="adaptation gain of W1_hat, eq. (24)" causality="parameter" variability="tunable" min="0.0" start="100.0"/>
    <Float64 name="Gamma2" valueReference="35" description="adaptation gain of W2_hat, eq. (24)" causality="parameter" variability="tunable" min="0.0" start="100.0"/>
    <Float64 name="sigma1" valueReference="36" description="leakage of W1_hat, eq. (24)" causality="parameter" variability="tunable" min="0.0" start="0.05"/>
    <Float64 name="sigma2" valueReference="37" description="leakage of W2_hat, eq. (24)" causality="parameter" variability="tunable" min="0.0" start="0.05"/>
    <Float64 name="sigma_r" valueReference="38" description="leakage of D_r_hat, eq. (24)" causality="parameter" variability="tunable" min="0.0" start="0.05"/>
    <Float64 name="sigma_a" valueReference="39" description="leakage of D_a_hat, eq. (24)" causality="parameter" variability="tunable" min="0.0" start="0.05"/>
    <Float64 name="eta1" valueReference="40" description="smoothing width of tanh(e2/eta1), eq. (16)" causality="parameter" variability="tunable" min="0.0" start="0.1"/>
    <Float64 name="eta2" valueReference="41" description="smoothing width of tanh(e2/eta2), eq. (16)" causality="parameter" variability="tunable" min="0.0" start="0.1"/>
    <Float64 name="eta3" valueReference="42" description="smoothing width of tanh(e3/eta3), eq. (20)" causality="parameter" variability="tunable" min="0.0" start="0.1"/>
    <Float64 name="KN" valueReference="43" description="motor torque constant the controller assumes (units per joint: N.m/A, N.m/A, N/A)" causality="parameter" variability="fixed" min="0.0" start="30.0 30.0 30.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="nn_center_min" valueReference="44" description="first RBF centre (every component)" causality="parameter" variability="fixed" start="-3.0"/>
    <Float64 name="nn_center_max" valueReference="45" description="last RBF centre (every component)" causality="parameter" variability="fixed" start="3.0"/>
    <Float64 name="nn_width" valueReference="46" description="RBF width psi: h_j = exp(-|Z - c_j|^2 / psi^2)" causality="parameter" variability="fixed" min="0.0" start="10.0"/>
    <Float64 name="W1_0" valueReference="47" description="initial value of every element of W1_hat" causality="parameter" variability="fixed" start="0.1"/>
    <Float64 name="W2_0" valueReference="48" description="initial value of every element of W2_hat" causality="parameter" variability="fixed" start="0.1"/>
    <Float64 name="Dr_0" valueReference="49" description="initial value of every element of D_r_hat" causality="parameter" variability="fixed" start="0.1"/>
    <Float64 name="Da_0" valueReference="50" description="initial value of every element of D_a_hat" causality="parameter" variability="fixed" start="0.1"/>
    <Float64 name="a_u" valueReference="51" description="upper-bound decay amplitude of eq. (33): k_upper = a_u exp(-t) + x_d + a_o (units per joint: rad, rad, m)" causality="parameter" variability="fixed" min="0.0" start="0.0 0.8 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="a_l" valueReference="52" description="lower-bound decay amplitude of eq. (33): k_lower = -a_l exp(-t) + x_d - a_o (units per joint: rad, rad, m)" causality="parameter" variability="fixed" min="0.0" start="1.8 0.0 0.6">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="a_o" valueReference="53" description="steady half-width of the bounds, eq. (33) (units per joint: rad, rad, m)" causality="parameter" variability="fixed" min="0.0" start="0.2 0.2 0.2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="traj_amp" valueReference="54" description="built-in reference x_d = amp sin(freq t) exp(-decay t): amplitude (units per joint: rad, rad, m)" causality="parameter" variability="fixed" start="1.0 0.5 0.2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="traj_freq" valueReference="55" description="built-in reference: angular frequency" causality="parameter" variability="fixed" unit="1/s" start="2.0 1.0 1.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="traj_decay" valueReference="56" description="built-in reference: decay rate" causality="parameter" variability="fixed" unit="1/s" start="0.2 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Boolean name="external_reference" valueReference="57" description="false: built-in x_d and eq. (33) bounds; true: the ref_* inputs" causality="parameter" variability="fixed" start="false"/>
    <Enumeration name="adaptation_method" valueReference="58" description="how the adaptive states advance over a step with the inputs held: 0 = exact solution of the held dynamics (default), 1 = explicit Euler at the step&apos;s start" causality="parameter" variability="fixed" declaredType="AdaptationMethod" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies="1 2 3 4 5 6 7 8 9"/>
    <Output valueReference="11" dependencies="1 2 3 4 5 6 7 8 9"/>
    <Output valueReference="12" dependencies="1 2 3 4 5 6 7 8 9"/>
    <Output valueReference="13" dependencies="1 2 3 4 5 6 7 8 9"/>
    <Output valueReference="14" dependencies="1 2 3 4 5 6 7 8 9"/>
    <Output valueReference="15" dependencies="1 2 3 4 5 6 7 8 9"/>
    <Output valueReference="16" dependencies="1 2 3 4 5 6 7 8 9"/>
    <Output valueReference="17" dependencies="1 2 3 4 5 6 7 8 9"/>
    <Output valueReference="18" dependencies="1 2 3 4 5 6 7 8 9"/>
    <Output valueReference="19" dependencies="1 2 3 4 5 6 7 8 9"/>
    <Output valueReference="20" dependencies="1 2 3 4 5 6 7 8 9"/>
    <Output valueReference="21" dependencies="1 2 3 4 5 6 7 8 9"/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="26" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <InitialUnknown valueReference="10" dependencies="1 2 3 4 5 6 7 8 9 28 29 30 31 32 33 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57"/>
    <InitialUnknown valueReference="11" dependencies="1 2 3 4 5 6 7 8 9 28 29 30 31 32 33 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57"/>
    <InitialUnknown valueReference="12" dependencies="1 2 3 4 5 6 7 8 9 28 29 30 31 32 33 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57"/>
    <InitialUnknown valueReference="13" dependencies="1 2 3 4 5 6 7 8 9 28 29 30 31 32 33 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57"/>
    <InitialUnknown valueReference="14" dependencies="1 2 3 4 5 6 7 8 9 28 29 30 31 32 33 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57"/>
    <InitialUnknown valueReference="15" dependencies="4 54 55 56 57"/>
    <InitialUnknown valueReference="16" dependencies="4 6 51 53 54 55 56 57"/>
    <InitialUnknown valueReference="17" dependencies="4 7 52 53 54 55 56 57"/>
    <InitialUnknown valueReference="18" dependencies="1 4 54 55 56 57"/>
    <InitialUnknown valueReference="19" dependencies="1 2 4 5 6 7 8 9 28 51 52 53 54 55 56 57"/>
    <InitialUnknown valueReference="20" dependencies="1 4 6 7 51 52 53 54 55 56 57"/>
    <InitialUnknown valueReference="21" dependencies="1 4 5 6 7 8 9 28 51 52 53 54 55 56 57"/>
    <InitialUnknown valueReference="22" dependencies="47"/>
    <InitialUnknown valueReference="23" dependencies="48"/>
    <InitialUnknown valueReference="24" dependencies="47"/>
    <InitialUnknown valueReference="25" dependencies="48"/>
    <InitialUnknown valueReference="26" dependencies="49"/>
    <InitialUnknown valueReference="27" dependencies="50"/>
  </ModelStructure>
</fmiModelDescription>
