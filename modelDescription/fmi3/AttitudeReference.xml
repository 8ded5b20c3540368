<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AttitudeReference" instantiationToken="{6f1d3a2e-9c4b-4e7a-8d15-2b7c0e9a4f31}" description="Attitude command phi_ref, theta_ref, psi_ref (a sinusoid plus a prefiltered step per axis) with closed-form first and second derivatives; finite outputs over the time domain |t| &lt;= 1e9 s" author="the quadrotor-fmu contributors" version="0.1.0" copyright="Copyright (c) 2026 the quadrotor-fmu contributors" license="MIT OR Apache-2.0" generationTool="quadrotor-fmu 0.1.0 (Rust FMI export core, FMI 3.0 face)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="AttitudeReference" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="true" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Category name="logStatusWarning" description="Log messages with status fmi3Warning"/>
    <Category name="logStatusDiscard" description="Log messages with status fmi3Discard"/>
    <Category name="logStatusError" description="Log messages with status fmi3Error (always on)"/>
    <Category name="logStatusFatal" description="Log messages with status fmi3Fatal (always on)"/>
    <Category name="logCalls" description="Trace every FMI function call with its arguments"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="60.0" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000000" description="Simulation time: the independent variable (a get returns the current time)" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="phi_ref" valueReference="0" description="Roll command phi_ref(t)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="theta_ref" valueReference="1" description="Pitch command theta_ref(t)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="psi_ref" valueReference="2" description="Yaw command psi_ref(t)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="phi_ref_dot" valueReference="3" description="d(phi_ref)/dt, closed form" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="theta_ref_dot" valueReference="4" description="d(theta_ref)/dt, closed form" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="psi_ref_dot" valueReference="5" description="d(psi_ref)/dt, closed form" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="phi_ref_ddot" valueReference="6" description="d2(phi_ref)/dt2, closed form" causality="output" variability="continuous" initial="calculated" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="theta_ref_ddot" valueReference="7" description="d2(theta_ref)/dt2, closed form" causality="output" variability="continuous" initial="calculated" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="psi_ref_ddot" valueReference="8" description="d2(psi_ref)/dt2, closed form" causality="output" variability="continuous" initial="calculated" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="phi_ref_offset" valueReference="100" description="Constant part of phi_ref (paper: 0; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="theta_ref_offset" valueReference="101" description="Constant part of theta_ref (paper: 0; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="psi_ref_offset" valueReference="102" description="Constant part of psi_ref (paper: 40 deg; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.6981317007977318"/>
    <Float64 name="phi_ref_amplitude" valueReference="103" description="Amplitude of the sinusoid amplitude*sin(omega*t + phase) in phi_ref (paper: 10 deg; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.17453292519943295"/>
    <Float64 name="theta_ref_amplitude" valueReference="104" description="Amplitude of the sinusoid in theta_ref (paper: 10 deg; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.17453292519943295"/>
    <Float64 name="psi_ref_amplitude" valueReference="105" description="Amplitude of the sinusoid in psi_ref (paper: 0; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="phi_ref_omega" valueReference="106" description="Angular frequency of the sinusoid in phi_ref (paper: 0.3; |.| &lt;= 1e4 rad/s: omega*t resolved over |t| &lt;= 1e9 s)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="-10000.0" max="10000.0" start="0.3"/>
    <Float64 name="theta_ref_omega" valueReference="107" description="Angular frequency of the sinusoid in theta_ref (paper: 0.3; |.| &lt;= 1e4 rad/s)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="-10000.0" max="10000.0" start="0.3"/>
    <Float64 name="psi_ref_omega" valueReference="108" description="Angular frequency of the sinusoid in psi_ref (|.| &lt;= 1e4 rad/s)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="-10000.0" max="10000.0" start="0.0"/>
    <Float64 name="phi_ref_phase" valueReference="109" description="Phase of the sinusoid in phi_ref (|.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="theta_ref_phase" valueReference="110" description="Phase of the sinusoid in theta_ref (paper: pi/2, a cosine; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="1.5707963267948966"/>
    <Float64 name="psi_ref_phase" valueReference="111" description="Phase of the sinusoid in psi_ref (|.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="phi_ref_step_time" valueReference="112" description="Time of the step in phi_ref (|.| &lt;= 1e9 s, the time domain)" causality="parameter" variability="fixed" initial="exact" unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    <Float64 name="theta_ref_step_time" valueReference="113" description="Time of the step in theta_ref (|.| &lt;= 1e9 s)" causality="parameter" variability="fixed" initial="exact" unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    <Float64 name="psi_ref_step_time" valueReference="114" description="Time of the step in psi_ref (|.| &lt;= 1e9 s)" causality="parameter" variability="fixed" initial="exact" unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    <Float64 name="phi_ref_step_height" valueReference="115" description="Height H of the step in phi_ref (0: none; |.| &lt;= 1e3 rad), shaped H*(1 - (1 + wn*tau)*exp(-wn*tau)), tau = t - step_time &gt;= 0" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="theta_ref_step_height" valueReference="116" description="Height H of the step in theta_ref (0: none; |.| &lt;= 1e3 rad), shaped like phi_ref&apos;s" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="psi_ref_step_height" valueReference="117" description="Height H of the step in psi_ref (0: none; |.| &lt;= 1e3 rad), shaped like phi_ref&apos;s" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="phi_ref_step_omega_n" valueReference="118" description="Natural frequency wn (&gt; 0, &lt;= 1e4 rad/s) of the critically damped prefilter of the step in phi_ref" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0.0" max="10000.0" start="5.0"/>
    <Float64 name="theta_ref_step_omega_n" valueReference="119" description="Natural frequency wn (&gt; 0, &lt;= 1e4 rad/s) of the step prefilter in theta_ref" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0.0" max="10000.0" start="5.0"/>
    <Float64 name="psi_ref_step_omega_n" valueReference="120" description="Natural frequency wn (&gt; 0, &lt;= 1e4 rad/s) of the step prefilter in psi_ref" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0.0" max="10000.0" start="5.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0" dependencies="1000000" dependenciesKind="dependent"/>
    <Output valueReference="1" dependencies="1000000" dependenciesKind="dependent"/>
    <Output valueReference="2" dependencies="1000000" dependenciesKind="dependent"/>
    <Output valueReference="3" dependencies="1000000" dependenciesKind="dependent"/>
    <Output valueReference="4" dependencies="1000000" dependenciesKind="dependent"/>
    <Output valueReference="5" dependencies="1000000" dependenciesKind="dependent"/>
    <Output valueReference="6" dependencies="1000000" dependenciesKind="dependent"/>
    <Output valueReference="7" dependencies="1000000" dependenciesKind="dependent"/>
    <Output valueReference="8" dependencies="1000000" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="0"/>
    <InitialUnknown valueReference="1"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
  </ModelStructure>
</fmiModelDescription>
