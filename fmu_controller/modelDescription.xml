<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Neural adaptive barrier controller" guid="{c4473ce2-4e0b-0ba9-2e5f-405d11be209f}" description="Neural adaptive tracking controller with tangent-type time-varying barrier Lyapunov functions, RBF networks and smooth input saturation for a 3-joint RRP arm driven by DC motors, eqs. (5)-(24) and (33) of the paper" author="fmu-barrier-control project" version="0.1.0" generationTool="model_description 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="fmu_controller" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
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
    <ScalarVariable name="q[1]" valueReference="0" description="measured joint position, joint 1" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="q[2]" valueReference="1" description="measured joint position, joint 2" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="q[3]" valueReference="2" description="measured joint position, joint 3" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="qd[1]" valueReference="3" description="measured joint velocity, joint 1" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="qd[2]" valueReference="4" description="measured joint velocity, joint 2" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="qd[3]" valueReference="5" description="measured joint velocity, joint 3" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="I[1]" valueReference="6" description="measured armature current, joint 1" causality="input" variability="continuous">
      <Real unit="A" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="I[2]" valueReference="7" description="measured armature current, joint 2" causality="input" variability="continuous">
      <Real unit="A" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="I[3]" valueReference="8" description="measured armature current, joint 3" causality="input" variability="continuous">
      <Real unit="A" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="ref_x_d[1]" valueReference="9" description="external reference x_d (read when external_reference), joint 1" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="ref_x_d[2]" valueReference="10" description="external reference x_d (read when external_reference), joint 2" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="ref_x_d[3]" valueReference="11" description="external reference x_d (read when external_reference), joint 3" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="ref_x_d_dot[1]" valueReference="12" description="time derivative of the external reference, joint 1" causality="input" variability="continuous">
      <Real unit="rad/s" start="2.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="ref_x_d_dot[2]" valueReference="13" description="time derivative of the external reference, joint 2" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.5"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="ref_x_d_dot[3]" valueReference="14" description="time derivative of the external reference, joint 3" causality="input" variability="continuous">
      <Real unit="m/s" start="0.2"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="ref_k_upper[1]" valueReference="15" description="external upper bound (read when external_reference), joint 1" causality="input" variability="continuous">
      <Real unit="rad" start="0.2"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="ref_k_upper[2]" valueReference="16" description="external upper bound (read when external_reference), joint 2" causality="input" variability="continuous">
      <Real unit="rad" start="1.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="ref_k_upper[3]" valueReference="17" description="external upper bound (read when external_reference), joint 3" causality="input" variability="continuous">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="ref_k_lower[1]" valueReference="18" description="external lower bound (read when external_reference), joint 1" causality="input" variability="continuous">
      <Real unit="rad" start="-2.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="ref_k_lower[2]" valueReference="19" description="external lower bound (read when external_reference), joint 2" causality="input" variability="continuous">
      <Real unit="rad" start="-0.2"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="ref_k_lower[3]" valueReference="20" description="external lower bound (read when external_reference), joint 3" causality="input" variability="continuous">
      <Real unit="m" start="-0.8"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="ref_k_upper_dot[1]" valueReference="21" description="time derivative of the external upper bound, joint 1" causality="input" variability="continuous">
      <Real unit="rad/s" start="2.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="ref_k_upper_dot[2]" valueReference="22" description="time derivative of the external upper bound, joint 2" causality="input" variability="continuous">
      <Real unit="rad/s" start="-0.30000000000000004"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="ref_k_upper_dot[3]" valueReference="23" description="time derivative of the external upper bound, joint 3" causality="input" variability="continuous">
      <Real unit="m/s" start="0.2"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="ref_k_lower_dot[1]" valueReference="24" description="time derivative of the external lower bound, joint 1" causality="input" variability="continuous">
      <Real unit="rad/s" start="3.8"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="ref_k_lower_dot[2]" valueReference="25" description="time derivative of the external lower bound, joint 2" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.5"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="ref_k_lower_dot[3]" valueReference="26" description="time derivative of the external lower bound, joint 3" causality="input" variability="continuous">
      <Real unit="m/s" start="0.8"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="U[1]" valueReference="27" description="saturated armature voltage command U = u_M tanh(u/u_M), eq. (21), joint 1" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="U[2]" valueReference="28" description="saturated armature voltage command U = u_M tanh(u/u_M), eq. (21), joint 2" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="U[3]" valueReference="29" description="saturated armature voltage command U = u_M tanh(u/u_M), eq. (21), joint 3" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="u[1]" valueReference="30" description="unsaturated voltage command u, eq. (20), joint 1" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="u[2]" valueReference="31" description="unsaturated voltage command u, eq. (20), joint 2" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="u[3]" valueReference="32" description="unsaturated voltage command u, eq. (20), joint 3" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="tau_d[1]" valueReference="33" description="desired current tau_d, eq. (16), joint 1" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="tau_d[2]" valueReference="34" description="desired current tau_d, eq. (16), joint 2" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="tau_d[3]" valueReference="35" description="desired current tau_d, eq. (16), joint 3" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="T_d[1]" valueReference="36" description="saturated desired current T_d = tau_M tanh(tau_d/tau_M), eq. (17), joint 1" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="T_d[2]" valueReference="37" description="saturated desired current T_d = tau_M tanh(tau_d/tau_M), eq. (17), joint 2" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="T_d[3]" valueReference="38" description="saturated desired current T_d = tau_M tanh(tau_d/tau_M), eq. (17), joint 3" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="e3[1]" valueReference="39" description="current error e3 = I - T_d, joint 1" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="e3[2]" valueReference="40" description="current error e3 = I - T_d, joint 2" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="e3[3]" valueReference="41" description="current error e3 = I - T_d, joint 3" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="x_d[1]" valueReference="42" description="reference in use, joint 1" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="x_d[2]" valueReference="43" description="reference in use, joint 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="x_d[3]" valueReference="44" description="reference in use, joint 3" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="k_upper[1]" valueReference="45" description="upper bound in use, eq. (33), joint 1" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="k_upper[2]" valueReference="46" description="upper bound in use, eq. (33), joint 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="k_upper[3]" valueReference="47" description="upper bound in use, eq. (33), joint 3" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="k_lower[1]" valueReference="48" description="lower bound in use, eq. (33), joint 1" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="k_lower[2]" valueReference="49" description="lower bound in use, eq. (33), joint 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="k_lower[3]" valueReference="50" description="lower bound in use, eq. (33), joint 3" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="e1[1]" valueReference="51" description="position error e1 = q - x_d, joint 1" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="e1[2]" valueReference="52" description="position error e1 = q - x_d, joint 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="e1[3]" valueReference="53" description="position error e1 = q - x_d, joint 3" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="e2[1]" valueReference="54" description="velocity error e2 = qd - alpha, joint 1" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="e2[2]" valueReference="55" description="velocity error e2 = qd - alpha, joint 2" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="e2[3]" valueReference="56" description="velocity error e2 = qd - alpha, joint 3" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="xi[1]" valueReference="57" description="barrier coordinate xi = e1/k_b, eq. (6); the constraint is abs(xi) &lt; 1, joint 1" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="xi[2]" valueReference="58" description="barrier coordinate xi = e1/k_b, eq. (6); the constraint is abs(xi) &lt; 1, joint 2" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="xi[3]" valueReference="59" description="barrier coordinate xi = e1/k_b, eq. (6); the constraint is abs(xi) &lt; 1, joint 3" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="alpha[1]" valueReference="60" description="virtual velocity alpha, eq. (10), joint 1" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="alpha[2]" valueReference="61" description="virtual velocity alpha, eq. (10), joint 2" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="alpha[3]" valueReference="62" description="virtual velocity alpha, eq. (10), joint 3" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="W1_norm" valueReference="63" description="Frobenius norm of the NN weights W1_hat (l x n)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="W2_norm" valueReference="64" description="Frobenius norm of the NN weights W2_hat (l x n)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="Dr_hat[1]" valueReference="65" description="disturbance-bound estimate D_r_hat, joint 1" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="Dr_hat[2]" valueReference="66" description="disturbance-bound estimate D_r_hat, joint 2" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="Dr_hat[3]" valueReference="67" description="disturbance-bound estimate D_r_hat, joint 3" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="Da_hat[1]" valueReference="68" description="disturbance-bound estimate D_a_hat, joint 1" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="Da_hat[2]" valueReference="69" description="disturbance-bound estimate D_a_hat, joint 2" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="Da_hat[3]" valueReference="70" description="disturbance-bound estimate D_a_hat, joint 3" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="k1[1]" valueReference="71" description="position-error gain k1, eq. (10), joint 1" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0.0" start="3.0"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="k1[2]" valueReference="72" description="position-error gain k1, eq. (10), joint 2" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0.0" start="3.0"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="k1[3]" valueReference="73" description="position-error gain k1, eq. (10), joint 3" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0.0" start="3.0"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="k2[1]" valueReference="74" description="velocity-error gain k2, eq. (16), joint 1" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="k2[2]" valueReference="75" description="velocity-error gain k2, eq. (16), joint 2" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="k2[3]" valueReference="76" description="velocity-error gain k2, eq. (16), joint 3" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="k3[1]" valueReference="77" description="current-error gain k3, eq. (20), joint 1" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="k3[2]" valueReference="78" description="current-error gain k3, eq. (20), joint 2" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="k3[3]" valueReference="79" description="current-error gain k3, eq. (20), joint 3" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="f_bar[1]" valueReference="80" description="friction bound f_bar, eq. (16), joint 1" causality="parameter" variability="tunable">
      <Real unit="N.m" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="f_bar[2]" valueReference="81" description="friction bound f_bar, eq. (16), joint 2" causality="parameter" variability="tunable">
      <Real unit="N.m" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="f_bar[3]" valueReference="82" description="friction bound f_bar, eq. (16), joint 3" causality="parameter" variability="tunable">
      <Real unit="N" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="tau_M[1]" valueReference="83" description="limit of the desired current T_d, joint 1" causality="parameter" variability="tunable">
      <Real unit="A" min="0.0" start="30.0"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="tau_M[2]" valueReference="84" description="limit of the desired current T_d, joint 2" causality="parameter" variability="tunable">
      <Real unit="A" min="0.0" start="30.0"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="tau_M[3]" valueReference="85" description="limit of the desired current T_d, joint 3" causality="parameter" variability="tunable">
      <Real unit="A" min="0.0" start="20.0"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="u_M[1]" valueReference="86" description="limit of the voltage U, joint 1" causality="parameter" variability="tunable">
      <Real unit="V" min="0.0" start="30.0"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="u_M[2]" valueReference="87" description="limit of the voltage U, joint 2" causality="parameter" variability="tunable">
      <Real unit="V" min="0.0" start="30.0"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="u_M[3]" valueReference="88" description="limit of the voltage U, joint 3" causality="parameter" variability="tunable">
      <Real unit="V" min="0.0" start="20.0"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="Gamma1" valueReference="89" description="adaptation gain of W1_hat, eq. (24)" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="Gamma2" valueReference="90" description="adaptation gain of W2_hat, eq. (24)" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="sigma1" valueReference="91" description="leakage of W1_hat, eq. (24)" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="sigma2" valueReference="92" description="leakage of W2_hat, eq. (24)" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="sigma_r" valueReference="93" description="leakage of D_r_hat, eq. (24)" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="sigma_a" valueReference="94" description="leakage of D_a_hat, eq. (24)" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="eta1" valueReference="95" description="smoothing width of tanh(e2/eta1), eq. (16)" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="eta2" valueReference="96" description="smoothing width of tanh(e2/eta2), eq. (16)" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="eta3" valueReference="97" description="smoothing width of tanh(e3/eta3), eq. (20)" causality="parameter" variability="tunable">
      <Real unit="1" min="0.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="KN[1]" valueReference="98" description="motor torque constant the controller assumes, joint 1" causality="parameter" variability="fixed">
      <Real unit="N.m/A" min="0.0" start="30.0"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="KN[2]" valueReference="99" description="motor torque constant the controller assumes, joint 2" causality="parameter" variability="fixed">
      <Real unit="N.m/A" min="0.0" start="30.0"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="KN[3]" valueReference="100" description="motor torque constant the controller assumes, joint 3" causality="parameter" variability="fixed">
      <Real unit="N/A" min="0.0" start="30.0"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="nn_center_min" valueReference="101" description="first RBF centre (every component)" causality="parameter" variability="fixed">
      <Real unit="1" start="-3.0"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="nn_center_max" valueReference="102" description="last RBF centre (every component)" causality="parameter" variability="fixed">
      <Real unit="1" start="3.0"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="nn_width" valueReference="103" description="RBF width psi: h_j = exp(-|Z - c_j|^2 / psi^2)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="W1_0" valueReference="104" description="initial value of every element of W1_hat" causality="parameter" variability="fixed">
      <Real unit="1" start="0.1"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="W2_0" valueReference="105" description="initial value of every element of W2_hat" causality="parameter" variability="fixed">
      <Real unit="1" start="0.1"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="Dr_0" valueReference="106" description="initial value of every element of D_r_hat" causality="parameter" variability="fixed">
      <Real unit="1" start="0.1"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="Da_0" valueReference="107" description="initial value of every element of D_a_hat" causality="parameter" variability="fixed">
      <Real unit="1" start="0.1"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="a_u[1]" valueReference="108" description="upper-bound decay amplitude of eq. (33): k_upper = a_u exp(-t) + x_d + a_o, joint 1" causality="parameter" variability="fixed">
      <Real unit="rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="a_u[2]" valueReference="109" description="upper-bound decay amplitude of eq. (33): k_upper = a_u exp(-t) + x_d + a_o, joint 2" causality="parameter" variability="fixed">
      <Real unit="rad" min="0.0" start="0.8"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="a_u[3]" valueReference="110" description="upper-bound decay amplitude of eq. (33): k_upper = a_u exp(-t) + x_d + a_o, joint 3" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="a_l[1]" valueReference="111" description="lower-bound decay amplitude of eq. (33): k_lower = -a_l exp(-t) + x_d - a_o, joint 1" causality="parameter" variability="fixed">
      <Real unit="rad" min="0.0" start="1.8"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="a_l[2]" valueReference="112" description="lower-bound decay amplitude of eq. (33): k_lower = -a_l exp(-t) + x_d - a_o, joint 2" causality="parameter" variability="fixed">
      <Real unit="rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="a_l[3]" valueReference="113" description="lower-bound decay amplitude of eq. (33): k_lower = -a_l exp(-t) + x_d - a_o, joint 3" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.6"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="a_o[1]" valueReference="114" description="steady half-width of the bounds, eq. (33), joint 1" causality="parameter" variability="fixed">
      <Real unit="rad" min="0.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="a_o[2]" valueReference="115" description="steady half-width of the bounds, eq. (33), joint 2" causality="parameter" variability="fixed">
      <Real unit="rad" min="0.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="a_o[3]" valueReference="116" description="steady half-width of the bounds, eq. (33), joint 3" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="traj_amp[1]" valueReference="117" description="built-in reference x_d = amp sin(freq t) exp(-decay t): amplitude, joint 1" causality="parameter" variability="fixed">
      <Real unit="rad" start="1.0"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="traj_amp[2]" valueReference="118" description="built-in reference x_d = amp sin(freq t) exp(-decay t): amplitude, joint 2" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.5"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="traj_amp[3]" valueReference="119" description="built-in reference x_d = amp sin(freq t) exp(-decay t): amplitude, joint 3" causality="parameter" variability="fixed">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="traj_freq[1]" valueReference="120" description="built-in reference: angular frequency, joint 1" causality="parameter" variability="fixed">
      <Real unit="1/s" start="2.0"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="traj_freq[2]" valueReference="121" description="built-in reference: angular frequency, joint 2" causality="parameter" variability="fixed">
      <Real unit="1/s" start="1.0"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="traj_freq[3]" valueReference="122" description="built-in reference: angular frequency, joint 3" causality="parameter" variability="fixed">
      <Real unit="1/s" start="1.0"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="traj_decay[1]" valueReference="123" description="built-in reference: decay rate, joint 1" causality="parameter" variability="fixed">
      <Real unit="1/s" start="0.2"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="traj_decay[2]" valueReference="124" description="built-in reference: decay rate, joint 2" causality="parameter" variability="fixed">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="traj_decay[3]" valueReference="125" description="built-in reference: decay rate, joint 3" causality="parameter" variability="fixed">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="external_reference" valueReference="0" description="false: built-in x_d and eq. (33) bounds; true: the ref_* inputs" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="adaptation_method" valueReference="0" description="how the adaptive states advance over a step with the inputs held: 0 = exact solution of the held dynamics (default), 1 = explicit Euler at the step&apos;s start" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="43" dependencies="1 4 7 10 13 16 19 22 25"/>
      <Unknown index="44" dependencies="2 5 8 11 14 17 20 23 26"/>
      <Unknown index="45" dependencies="3 6 9 12 15 18 21 24 27"/>
      <Unknown index="46" dependencies="1 4 7 10 13 16 19 22 25"/>
      <Unknown index="47" dependencies="2 5 8 11 14 17 20 23 26"/>
      <Unknown index="48" dependencies="3 6 9 12 15 18 21 24 27"/>
      <Unknown index="49" dependencies="1 4 7 10 13 16 19 22 25"/>
      <Unknown index="50" dependencies="2 5 8 11 14 17 20 23 26"/>
      <Unknown index="51" dependencies="3 6 9 12 15 18 21 24 27"/>
      <Unknown index="52" dependencies="1 4 7 10 13 16 19 22 25"/>
      <Unknown index="53" dependencies="2 5 8 11 14 17 20 23 26"/>
      <Unknown index="54" dependencies="3 6 9 12 15 18 21 24 27"/>
      <Unknown index="55" dependencies="1 4 7 10 13 16 19 22 25"/>
      <Unknown index="56" dependencies="2 5 8 11 14 17 20 23 26"/>
      <Unknown index="57" dependencies="3 6 9 12 15 18 21 24 27"/>
      <Unknown index="58" dependencies="1 4 7 10 13 16 19 22 25"/>
      <Unknown index="59" dependencies="2 5 8 11 14 17 20 23 26"/>
      <Unknown index="60" dependencies="3 6 9 12 15 18 21 24 27"/>
      <Unknown index="61" dependencies="1 4 7 10 13 16 19 22 25"/>
      <Unknown index="62" dependencies="2 5 8 11 14 17 20 23 26"/>
      <Unknown index="63" dependencies="3 6 9 12 15 18 21 24 27"/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127"/>
      <Unknown index="43" dependencies="10 118 121 124 127"/>
      <Unknown index="44" dependencies="11 119 122 125 127"/>
      <Unknown index="45" dependencies="12 120 123 126 127"/>
      <Unknown index="46" dependencies="10 16 109 115 118 121 124 127"/>
      <Unknown index="47" dependencies="11 17 110 116 119 122 125 127"/>
      <Unknown index="48" dependencies="12 18 111 117 120 123 126 127"/>
      <Unknown index="49" dependencies="10 19 112 115 118 121 124 127"/>
      <Unknown index="50" dependencies="11 20 113 116 119 122 125 127"/>
      <Unknown index="51" dependencies="12 21 114 117 120 123 126 127"/>
      <Unknown index="52" dependencies="1 10 118 121 124 127"/>
      <Unknown index="53" dependencies="2 11 119 122 125 127"/>
      <Unknown index="54" dependencies="3 12 120 123 126 127"/>
      <Unknown index="55" dependencies="1 4 10 13 16 19 22 25 72 109 112 115 118 121 124 127"/>
      <Unknown index="56" dependencies="2 5 11 14 17 20 23 26 73 110 113 116 119 122 125 127"/>
      <Unknown index="57" dependencies="3 6 12 15 18 21 24 27 74 111 114 117 120 123 126 127"/>
      <Unknown index="58" dependencies="1 10 16 19 109 112 115 118 121 124 127"/>
      <Unknown index="59" dependencies="2 11 17 20 110 113 116 119 122 125 127"/>
      <Unknown index="60" dependencies="3 12 18 21 111 114 117 120 123 126 127"/>
      <Unknown index="61" dependencies="1 10 13 16 19 22 25 72 109 112 115 118 121 124 127"/>
      <Unknown index="62" dependencies="2 11 14 17 20 23 26 73 110 113 116 119 122 125 127"/>
      <Unknown index="63" dependencies="3 12 15 18 21 24 27 74 111 114 117 120 123 126 127"/>
      <Unknown index="64" dependencies="105"/>
      <Unknown index="65" dependencies="106"/>
      <Unknown index="66" dependencies="107"/>
      <Unknown index="67" dependencies="107"/>
      <Unknown index="68" dependencies="107"/>
      <Unknown index="69" dependencies="108"/>
      <Unknown index="70" dependencies="108"/>
      <Unknown index="71" dependencies="108"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
