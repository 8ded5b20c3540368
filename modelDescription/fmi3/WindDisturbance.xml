<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="WindDisturbance" instantiationToken="{b3c1e8f0-4d2a-4a6b-9e37-5f0c2d8a1b94}" description="Disturbance torque on the body axes: sinusoids, a (1 - cos) gust, Gauss-Markov turbulence and CSV playback; finite outputs over the time domain |t| &lt;= 1e9 s" author="the quadrotor-fmu contributors" version="0.1.0" copyright="Copyright (c) 2026 the quadrotor-fmu contributors" license="MIT OR Apache-2.0" generationTool="quadrotor-fmu 0.1.0 (Rust FMI export core, FMI 3.0 face)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="WindDisturbance" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="true" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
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
    <Float64 name="D_x" valueReference="0" description="Disturbance torque about body x" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="D_y" valueReference="1" description="Disturbance torque about body y" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="D_z" valueReference="2" description="Disturbance torque about body z" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="D_x_offset" valueReference="100" description="Constant part of D_x (paper: 1; |.| &lt;= 1e3 N.m)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="-1000.0" max="1000.0" start="1.0"/>
    <Float64 name="D_y_offset" valueReference="101" description="Constant part of D_y (paper: 1; |.| &lt;= 1e3 N.m)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="-1000.0" max="1000.0" start="1.0"/>
    <Float64 name="D_z_offset" valueReference="102" description="Constant part of D_z (paper: 1; |.| &lt;= 1e3 N.m)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="-1000.0" max="1000.0" start="1.0"/>
    <Float64 name="D_x_amplitude" valueReference="103" description="Amplitude of the sinusoid amplitude*sin(omega*t + phase) in D_x (paper: 0.5; |.| &lt;= 1e3 N.m)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="-1000.0" max="1000.0" start="0.5"/>
    <Float64 name="D_y_amplitude" valueReference="104" description="Amplitude of the sinusoid in D_y (paper: 0.4; |.| &lt;= 1e3 N.m)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="-1000.0" max="1000.0" start="0.4"/>
    <Float64 name="D_z_amplitude" valueReference="105" description="Amplitude of the sinusoid in D_z (paper: 1; |.| &lt;= 1e3 N.m)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="-1000.0" max="1000.0" start="1.0"/>
    <Float64 name="D_x_omega" valueReference="106" description="Angular frequency of the sinusoid in D_x (paper: 2; |.| &lt;= 1e4 rad/s: omega*t resolved over |t| &lt;= 1e9 s)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="-10000.0" max="10000.0" start="2.0"/>
    <Float64 name="D_y_omega" valueReference="107" description="Angular frequency of the sinusoid in D_y (paper: 1; |.| &lt;= 1e4 rad/s)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="-10000.0" max="10000.0" start="1.0"/>
    <Float64 name="D_z_omega" valueReference="108" description="Angular frequency of the sinusoid in D_z (paper: 1.6; |.| &lt;= 1e4 rad/s)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="-10000.0" max="10000.0" start="1.6"/>
    <Float64 name="D_x_phase" valueReference="109" description="Phase of the sinusoid in D_x (paper: pi/2, a cosine; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="1.5707963267948966"/>
    <Float64 name="D_y_phase" valueReference="110" description="Phase of the sinusoid in D_y (paper: 0; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="D_z_phase" valueReference="111" description="Phase of the sinusoid in D_z (paper: pi/2, a cosine; |.| &lt;= 1e3 rad)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1000.0" max="1000.0" start="1.5707963267948966"/>
    <Float64 name="D_x_gust" valueReference="112" description="Peak of the (1 - cos) gust in D_x: peak*(1 - cos(2*pi*(t - gust_start)/gust_duration))/2 during the gust (|.| &lt;= 1e3 N.m)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="D_y_gust" valueReference="113" description="Peak of the (1 - cos) gust in D_y (|.| &lt;= 1e3 N.m)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="D_z_gust" valueReference="114" description="Peak of the (1 - cos) gust in D_z (|.| &lt;= 1e3 N.m)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="gust_start" valueReference="115" description="Start time of the gust (|.| &lt;= 1e9 s, the time domain)" causality="parameter" variability="fixed" initial="exact" unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    <Float64 name="gust_duration" valueReference="116" description="Duration of the gust (&gt; 0, &lt;= 1e9 s)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="1000000000.0" start="1.0"/>
    <Float64 name="D_x_turbulence_std" valueReference="117" description="Standard deviation of the Gauss-Markov turbulence in D_x (0: none; &lt;= 1e3 N.m)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0.0" max="1000.0" start="0.0"/>
    <Float64 name="D_y_turbulence_std" valueReference="118" description="Standard deviation of the Gauss-Markov turbulence in D_y (0: none; &lt;= 1e3 N.m)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0.0" max="1000.0" start="0.0"/>
    <Float64 name="D_z_turbulence_std" valueReference="119" description="Standard deviation of the Gauss-Markov turbulence in D_z (0: none; &lt;= 1e3 N.m)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0.0" max="1000.0" start="0.0"/>
    <Float64 name="turbulence_tau" valueReference="120" description="Correlation time of the turbulence (&gt; 0, &lt;= 1e9 s): autocorrelation std^2*exp(-|lag|/turbulence_tau)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="1000000000.0" start="0.5"/>
    <Int32 name="seed" valueReference="121" description="Seed of the turbulence generator (xorshift64* + Box-Muller): the same seed gives the same torques" causality="parameter" variability="fixed" initial="exact" start="1"/>
    <String name="csv_file" valueReference="122" description="CSV table added to D (linear interpolation, held beyond the ends); empty = none. Its header row must name the columns time, D_x, D_y and D_z (any order, other columns ignored, none of the four may be missing), then one row per time, times increasing, every slope finite; a regular file of at most 4 MiB and 20000 rows. An absolute path, or one relative to the resources/ folder of the unpacked FMU, which this FMU does not have as built: to ship a table inside the FMU, add it to the archive as resources/&lt;file&gt;.csv and give &lt;file&gt;.csv; a master that passes no resource location resolves a relative path against its working directory" causality="parameter" variability="fixed" initial="exact">
      <Start value=""/>
    </String>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0" dependencies="1000000" dependenciesKind="dependent"/>
    <Output valueReference="1" dependencies="1000000" dependenciesKind="dependent"/>
    <Output valueReference="2" dependencies="1000000" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="0"/>
    <InitialUnknown valueReference="1"/>
    <InitialUnknown valueReference="2"/>
  </ModelStructure>
</fmiModelDescription>
