<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="UsdeSmcController" guid="{c0f5e6a3-71d2-4b8e-9a4c-3e2d1f0b7a65}" description="USDE-based continuous sliding mode attitude controller with a double hyperbolic reaching law (eqs. 5, 9, 13, 18, 20)" author="the quadrotor-fmu contributors" version="0.1.0" copyright="Copyright (c) 2026 the quadrotor-fmu contributors" license="MIT OR Apache-2.0" generationTool="quadrotor-fmu 0.1.0 (Rust FMI 2.0 export runtime)" variableNamingConvention="structured" numberOfEventIndicators="0">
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
    <ScalarVariable name="phi" valueReference="0" description="Measured roll angle phi, x_11" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="theta" valueReference="1" description="Measured pitch angle theta, x_12 (|theta| &lt; 89 deg, Assumption 1)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="psi" valueReference="2" description="Measured yaw angle psi, x_13" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="p" valueReference="3" description="Measured body rate p, Omega_1" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="q" valueReference="4" description="Measured body rate q, Omega_2" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="r" valueReference="5" description="Measured body rate r, Omega_3" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="phi_ref" valueReference="6" description="Roll command x_11^d" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="theta_ref" valueReference="7" description="Pitch command x_12^d" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="psi_ref" valueReference="8" description="Yaw command x_13^d" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="phi_ref_dot" valueReference="9" description="Roll command rate dx_11^d/dt" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="theta_ref_dot" valueReference="10" description="Pitch command rate dx_12^d/dt" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="psi_ref_dot" valueReference="11" description="Yaw command rate dx_13^d/dt" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="phi_ref_ddot" valueReference="12" description="Roll command acceleration d2x_11^d/dt2, eq. (20)" causality="input" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="theta_ref_ddot" valueReference="13" description="Pitch command acceleration d2x_12^d/dt2, eq. (20)" causality="input" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="psi_ref_ddot" valueReference="14" description="Yaw command acceleration d2x_13^d/dt2, eq. (20)" causality="input" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="M_x" valueReference="100" description="Control torque M_1 = (I* W^-1 tau)_1, body x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="M_y" valueReference="101" description="Control torque M_2 = (I* W^-1 tau)_2, body y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="M_z" valueReference="102" description="Control torque M_3 = (I* W^-1 tau)_3, body z" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="G_hat_1" valueReference="103" description="USDE estimate G_hat_1 of the lumped disturbance, eq. (9)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="G_hat_2" valueReference="104" description="USDE estimate G_hat_2 of the lumped disturbance, eq. (9)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="G_hat_3" valueReference="105" description="USDE estimate G_hat_3 of the lumped disturbance, eq. (9)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="s_1" valueReference="106" description="Sliding variable s_1 = de_1/dt + mu_1 e_1, eq. (18)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="s_2" valueReference="107" description="Sliding variable s_2 = de_2/dt + mu_2 e_2, eq. (18)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="s_3" valueReference="108" description="Sliding variable s_3 = de_3/dt + mu_3 e_3, eq. (18)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="e_1" valueReference="109" description="Tracking error e_1 = x_11 - x_11^d" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="e_2" valueReference="110" description="Tracking error e_2 = x_12 - x_12^d" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="e_3" valueReference="111" description="Tracking error e_3 = x_13 - x_13^d" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="tau_1" valueReference="112" description="Virtual control tau_1 of eq. (20)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="tau_2" valueReference="113" description="Virtual control tau_2 of eq. (20)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="tau_3" valueReference="114" description="Virtual control tau_3 of eq. (20)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="a" valueReference="200" description="DHRL tanh slope a, eq. (13) (Table 1: 3)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="3.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="b" valueReference="201" description="DHRL cosh slope b, eq. (13) (Table 1: 0.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="k1_1" valueReference="202" description="DHRL gain k_11, eq. (13) (Table 1: 2.5)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="2.5"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="k1_2" valueReference="203" description="DHRL gain k_12, eq. (13) (Table 1: 2.5)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="2.5"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="k1_3" valueReference="204" description="DHRL gain k_13, eq. (13) (Table 1: 4)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="4.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="k2_1" valueReference="205" description="DHRL gain k_21, eq. (13) (Table 1: 2)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="k2_2" valueReference="206" description="DHRL gain k_22, eq. (13) (Table 1: 2)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="k2_3" valueReference="207" description="DHRL gain k_23, eq. (13) (Table 1: 3)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="3.0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="k3_1" valueReference="208" description="Linear SMC gain k_31, eq. (20) (Table 1: 1; Theorem 3 needs &gt; 0.5)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="k3_2" valueReference="209" description="Linear SMC gain k_32, eq. (20) (Table 1: 1; Theorem 3 needs &gt; 0.5)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="k3_3" valueReference="210" description="Linear SMC gain k_33, eq. (20) (Table 1: 1.5; Theorem 3 needs &gt; 0.5)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.5"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="mu_1" valueReference="211" description="Sliding surface slope mu_1, eq. (18) (Table 1: 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="mu_2" valueReference="212" description="Sliding surface slope mu_2, eq. (18) (Table 1: 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="mu_3" valueReference="213" description="Sliding surface slope mu_3, eq. (18) (Table 1: 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="k" valueReference="214" description="USDE filter time constant k, eq. (5) (Table 1: 0.05; Theorem 3 needs k &lt; 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="I_xx_nom" valueReference="215" description="Nominal inertia I*_x (Section IV-A: 0.23)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.23"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="I_yy_nom" valueReference="216" description="Nominal inertia I*_y (Section IV-A: 0.21)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.21"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="I_zz_nom" valueReference="217" description="Nominal inertia I*_z (Section IV-A: 0.39)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.39"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="gain_units" valueReference="218" description="Unit in which the gains act on the errors: 0 = rad (e in rad, s in rad/s), 1 = deg (e in deg, s in deg/s); the paper does not say" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="controller" valueReference="219" description="Structural parameter, which controller runs: 0 = the paper&apos;s USDE-based SMC with the DHRL; baselines with their tuned gains (src/model): 1 = CNTSMC with a sliding-mode observer, 2 = CNTSMC with a super-twisting observer, 3 = the SMC with an RBF-NN estimator, 4 = PX4-style cascade PID, 5 = INDI (uses k and I_nom)" causality="parameter" variability="fixed" initial="exact">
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
