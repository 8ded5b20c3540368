<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AttitudeReference" guid="{6f1d3a2e-9c4b-4e7a-8d15-2b7c0e9a4f31}" description="Attitude command phi_ref, theta_ref, psi_ref (a sinusoid plus a prefiltered step per axis) with closed-form first and second derivatives; finite outputs over the time domain |t| &lt;= 1e9 s" author="the quadrotor-fmu contributors" version="0.1.0" copyright="Copyright (c) 2026 the quadrotor-fmu contributors" license="MIT OR Apache-2.0" generationTool="quadrotor-fmu 0.1.0 (Rust FMI export core, FMI 2.0 face)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="AttitudeReference" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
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
    <ScalarVariable name="phi_ref" valueReference="0" description="Roll command phi_ref(t)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="theta_ref" valueReference="1" description="Pitch command theta_ref(t)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="psi_ref" valueReference="2" description="Yaw command psi_ref(t)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="phi_ref_dot" valueReference="3" description="d(phi_ref)/dt, closed form" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="theta_ref_dot" valueReference="4" description="d(theta_ref)/dt, closed form" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="psi_ref_dot" valueReference="5" description="d(psi_ref)/dt, closed form" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="phi_ref_ddot" valueReference="6" description="d2(phi_ref)/dt2, closed form" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="theta_ref_ddot" valueReference="7" description="d2(theta_ref)/dt2, closed form" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="psi_ref_ddot" valueReference="8" description="d2(psi_ref)/dt2, closed form" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="phi_ref_offset" valueReference="100" description="Constant part of phi_ref (paper: 0; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="theta_ref_offset" valueReference="101" description="Constant part of theta_ref (paper: 0; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="psi_ref_offset" valueReference="102" description="Constant part of psi_ref (paper: 40 deg; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.6981317007977318"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="phi_ref_amplitude" valueReference="103" description="Amplitude of the sinusoid amplitude*sin(omega*t + phase) in phi_ref (paper: 10 deg; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.17453292519943295"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="theta_ref_amplitude" valueReference="104" description="Amplitude of the sinusoid in theta_ref (paper: 10 deg; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.17453292519943295"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="psi_ref_amplitude" valueReference="105" description="Amplitude of the sinusoid in psi_ref (paper: 0; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="phi_ref_omega" valueReference="106" description="Angular frequency of the sinusoid in phi_ref (paper: 0.3; |.| &lt;= 1e4 rad/s: omega*t resolved over |t| &lt;= 1e9 s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="-10000.0" max="10000.0" start="0.3"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="theta_ref_omega" valueReference="107" description="Angular frequency of the sinusoid in theta_ref (paper: 0.3; |.| &lt;= 1e4 rad/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="-10000.0" max="10000.0" start="0.3"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="psi_ref_omega" valueReference="108" description="Angular frequency of the sinusoid in psi_ref (|.| &lt;= 1e4 rad/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="phi_ref_phase" valueReference="109" description="Phase of the sinusoid in phi_ref (|.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="theta_ref_phase" valueReference="110" description="Phase of the sinusoid in theta_ref (paper: pi/2, a cosine; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="1.5707963267948966"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="psi_ref_phase" valueReference="111" description="Phase of the sinusoid in psi_ref (|.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="phi_ref_step_time" valueReference="112" description="Time of the step in phi_ref (|.| &lt;= 1e9 s, the time domain)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="theta_ref_step_time" valueReference="113" description="Time of the step in theta_ref (|.| &lt;= 1e9 s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="psi_ref_step_time" valueReference="114" description="Time of the step in psi_ref (|.| &lt;= 1e9 s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="phi_ref_step_height" valueReference="115" description="Height H of the step in phi_ref (0: none; |.| &lt;= 1e3 rad), shaped H*(1 - (1 + wn*tau)*exp(-wn*tau)), tau = t - step_time &gt;= 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="theta_ref_step_height" valueReference="116" description="Height H of the step in theta_ref (0: none; |.| &lt;= 1e3 rad), shaped like phi_ref&apos;s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="psi_ref_step_height" valueReference="117" description="Height H of the step in psi_ref (0: none; |.| &lt;= 1e3 rad), shaped like phi_ref&apos;s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="phi_ref_step_omega_n" valueReference="118" description="Natural frequency wn (&gt; 0, &lt;= 1e4 rad/s) of the critically damped prefilter of the step in phi_ref" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0.0" max="10000.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="theta_ref_step_omega_n" valueReference="119" description="Natural frequency wn (&gt; 0, &lt;= 1e4 rad/s) of the step prefilter in theta_ref" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0.0" max="10000.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="psi_ref_step_omega_n" valueReference="120" description="Natural frequency wn (&gt; 0, &lt;= 1e4 rad/s) of the step prefilter in psi_ref" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0.0" max="10000.0" start="5.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
