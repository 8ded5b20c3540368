<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="UsdeSmcController" guid="{7b1590d1-66c3-4d48-b18a-e6a8c493672e}" description="USDE-based continuous sliding mode attitude controller with a double hyperbolic reaching law (eqs. 5, 9, 13, 18, 20)" author="the quadrotor-fmu contributors" version="0.1.0" copyright="Copyright (c) 2026 the quadrotor-fmu contributors" license="MIT OR Apache-2.0" generationTool="quadrotor-fmu 0.1.0 (Rust FMI export core, FMI 2.0 face)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="UsdeSmcController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Log messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Log messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Log messages with status fmi2Error (always on)"/>
    <Category name="logStatusFatal" description="Log messages with status fmi2Fatal (always on)"/>
    <Category name="logCalls" description="Trace every FMI function call with its arguments"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="60.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="phi" valueReference="0" description="Measured roll angle phi: the last rotation of the ZYX Euler sequence, about body x (x_11)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="theta" valueReference="1" description="Measured pitch angle theta, about the once-rotated y axis; |theta| must stay below 89 deg, where the Euler angles become singular (x_12, Assumption 1)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="psi" valueReference="2" description="Measured yaw angle psi, about the Earth-fixed z axis; any value, the error is taken the shortest way round when wrap_angle_errors (x_13)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="p" valueReference="3" description="Measured angular rate about body x, roll rate p (Omega_1)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="q" valueReference="4" description="Measured angular rate about body y, pitch rate q (Omega_2)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="r" valueReference="5" description="Measured angular rate about body z, yaw rate r (Omega_3)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="phi_ref" valueReference="6" description="Roll angle command (x_11^d)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="theta_ref" valueReference="7" description="Pitch angle command (x_12^d)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="psi_ref" valueReference="8" description="Yaw angle command (x_13^d)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="phi_ref_dot" valueReference="9" description="Rate of the roll command, 0 for a constant command (dx_11^d/dt)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="theta_ref_dot" valueReference="10" description="Rate of the pitch command, 0 for a constant command (dx_12^d/dt)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="psi_ref_dot" valueReference="11" description="Rate of the yaw command, 0 for a constant command (dx_13^d/dt)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="phi_ref_ddot" valueReference="12" description="Acceleration of the roll command, fed forward (d2x_11^d/dt2 of eq. 20)" causality="input" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="theta_ref_ddot" valueReference="13" description="Acceleration of the pitch command, fed forward (d2x_12^d/dt2 of eq. 20)" causality="input" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="psi_ref_ddot" valueReference="14" description="Acceleration of the yaw command, fed forward (d2x_13^d/dt2 of eq. 20)" causality="input" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="M_x" valueReference="100" description="Control torque about body x, to apply to the plant: the nominal inertia times the commanded acceleration (M_1 = (I* W^-1 tau)_1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="M_y" valueReference="101" description="Control torque about body y, to apply to the plant (M_2 = (I* W^-1 tau)_2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="M_z" valueReference="102" description="Control torque about body z, to apply to the plant (M_3 = (I* W^-1 tau)_3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="G_hat_1" valueReference="103" description="Estimated lumped disturbance of the roll axis: the Euler acceleration not explained by the control, from model error, coupling and outside torques (USDE estimate G_hat_1, eq. 9)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="G_hat_2" valueReference="104" description="Estimated lumped disturbance of the pitch axis (USDE estimate G_hat_2, eq. 9)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="G_hat_3" valueReference="105" description="Estimated lumped disturbance of the yaw axis (USDE estimate G_hat_3, eq. 9)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="s_1" valueReference="106" description="Sliding variable of the roll axis, de_1/dt + mu_1 e_1; the law drives it to 0 (eq. 18)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="s_2" valueReference="107" description="Sliding variable of the pitch axis, de_2/dt + mu_2 e_2 (eq. 18)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="s_3" valueReference="108" description="Sliding variable of the yaw axis, de_3/dt + mu_3 e_3 (eq. 18)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="e_1" valueReference="109" description="Roll tracking error phi - phi_ref, in (-pi, pi] when wrap_angle_errors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="e_2" valueReference="110" description="Pitch tracking error theta - theta_ref, in (-pi, pi] when wrap_angle_errors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="e_3" valueReference="111" description="Yaw tracking error psi - psi_ref, in (-pi, pi] when wrap_angle_errors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="tau_1" valueReference="112" description="Commanded roll Euler acceleration (virtual control tau_1 of eq. 20)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="tau_2" valueReference="113" description="Commanded pitch Euler acceleration (virtual control tau_2 of eq. 20)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="tau_3" valueReference="114" description="Commanded yaw Euler acceleration (virtual control tau_3 of eq. 20)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="a" valueReference="200" description="Slope of the reaching law&apos;s tanh term (&gt; 0), how sharply the correction near the sliding surface saturates; s/rad (gain_units = 0) or s/deg (1). Used by controller modes 0 and 3. Default 3 (a of eq. 13, Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real min="0.0" start="3.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="b" valueReference="201" description="Slope of the reaching law&apos;s cosh term, how fast the correction far from the sliding surface grows; s/rad (gain_units = 0) or s/deg (1). Used by controller modes 0 and 3. Default 0.1 (b of eq. 13, Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real min="0.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="k1_1" valueReference="202" description="Roll reaching-law gain of the tanh term, dominant near the sliding surface; rad/s2 (gain_units = 0) or deg/s2 (1). Used by controller modes 0 and 3. Default 2.5 (k_11 of eq. 13, Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real min="0.0" start="2.5"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="k1_2" valueReference="203" description="Pitch reaching-law gain of the tanh term; rad/s2 (gain_units = 0) or deg/s2 (1). Used by controller modes 0 and 3. Default 2.5 (k_12 of eq. 13, Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real min="0.0" start="2.5"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="k1_3" valueReference="204" description="Yaw reaching-law gain of the tanh term; rad/s2 (gain_units = 0) or deg/s2 (1). Used by controller modes 0 and 3. Default 4 (k_13 of eq. 13, Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real min="0.0" start="4.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="k2_1" valueReference="205" description="Roll reaching-law gain of the s cosh(b s) term (the odd form of eq. 13, -k2 s cosh(b s)), dominant far from the sliding surface. Used by controller modes 0 and 3. Default 2 (k_21 of eq. 13, Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="k2_2" valueReference="206" description="Pitch reaching-law gain of the s cosh(b s) term. Used by controller modes 0 and 3. Default 2 (k_22 of eq. 13, Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="k2_3" valueReference="207" description="Yaw reaching-law gain of the s cosh(b s) term. Used by controller modes 0 and 3. Default 3 (k_23 of eq. 13, Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="3.0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="k3_1" valueReference="208" description="Roll linear gain on the sliding variable; above 0.5 for the stability guarantee (a warning otherwise). Used by controller modes 0 and 3. Default 1 (k_31 of eq. 20, Table 1; Theorem 3)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="k3_2" valueReference="209" description="Pitch linear gain on the sliding variable; above 0.5 for the stability guarantee. Used by controller modes 0 and 3. Default 1 (k_32 of eq. 20, Table 1; Theorem 3)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="k3_3" valueReference="210" description="Yaw linear gain on the sliding variable; above 0.5 for the stability guarantee. Used by controller modes 0 and 3. Default 1.5 (k_33 of eq. 20, Table 1; Theorem 3)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="1.5"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="mu_1" valueReference="211" description="Roll sliding-surface slope (&gt; 0): on the surface the error decays like exp(-mu_1 t). Used by controller modes 0 and 3. Default 2 (mu_1 of eq. 18, Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="mu_2" valueReference="212" description="Pitch sliding-surface slope (&gt; 0). Used by controller modes 0 and 3. Default 2 (mu_2 of eq. 18, Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="mu_3" valueReference="213" description="Yaw sliding-surface slope (&gt; 0). Used by controller modes 0 and 3. Default 2 (mu_3 of eq. 18, Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="k" valueReference="214" description="Time constant of the disturbance estimator&apos;s low-pass filters (&gt; 0): smaller follows disturbances faster and passes more noise; below 1 s for the stability guarantee (a warning otherwise), and the communication step should not exceed it. Used by controller modes 0 and 5. Default 0.05 s (k of eq. 5, Table 1; Theorem 3)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" min="0.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="I_xx_nom" valueReference="215" description="Nominal inertia about body x that the controller assumes (&gt; 0; the plant&apos;s may differ). Used by every controller mode. Default 0.23 (I*_x, Section IV-A)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.23"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="I_yy_nom" valueReference="216" description="Nominal inertia about body y (&gt; 0) that the controller assumes. Used by every controller mode. Default 0.21 (I*_y, Section IV-A)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.21"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="I_zz_nom" valueReference="217" description="Nominal inertia about body z (&gt; 0) that the controller assumes. Used by every controller mode. Default 0.39 (I*_z, Section IV-A)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.39"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="gain_units" valueReference="218" description="Unit in which the gains act on the errors: 0 = rad (e in rad, s in rad/s), 1 = deg (e in deg, s in deg/s); the paper does not say. Used by controller modes 0 and 3" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="controller" valueReference="219" description="Which controller runs, fixed for the run: 0 = the USDE-based sliding-mode controller (the paper&apos;s); baselines with their own fixed gains: 1 = nonsingular terminal SMC with a sliding-mode observer, 2 = the same with a super-twisting observer, 3 = the paper&apos;s SMC with a neural-network estimator, 4 = PX4-style cascade PID, 5 = incremental nonlinear dynamic inversion (INDI)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="wrap_angle_errors" valueReference="220" description="Take each attitude error e = x - x_ref the shortest way round, in (-pi, pi] (a yaw command of +179 deg at -179 deg is 2 deg away, not 358 deg); false: the raw difference, as in the paper" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
