<?xml version="1.0" encoding="UTF-8"?>
<!-- The FMI 2.0 model description of the SccLBox FMU (docs/contracts/fmu.md), written by
     `scc-fmu` (its describe option) from the tables of the `lbox` apparatus; reviewed and
     committed. A test fails when this file differs from what the tables give. -->
<fmiModelDescription fmiVersion="2.0" modelName="SccLBox" guid="{3611ccbe-84be-47bd-9c0b-5c833a9127fa}"
  description="SPH simulation of the L-box test of self-compacting concrete (AL-Rubaye, Ch. 7), with the gate lifted over a finite time"
  author="libscc" version="0.1.0" generationTool="libscc scc-fmu" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="SccLBox" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="Pa"><BaseUnit kg="1" m="-1" s="-2"/></Unit>
    <Unit name="Pa.s"><BaseUnit kg="1" m="-1" s="-1"/></Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="J"><BaseUnit kg="1" m="2" s="-2"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Progress of the simulation: initialisation, steps, flow milestones"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusDiscard" description="Steps the model could not complete"/>
    <Category name="logStatusError" description="Refused calls and failures, with the reason"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="0.05"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"><Real unit="s"/></ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="gate_lift_time" valueReference="1" description="Time the gate takes to rise fully (0 = instantaneous)" causality="input" variability="continuous"><Real start="1" unit="s"/></ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="yield_stress" valueReference="2" description="Bingham yield stress tau_y" causality="input" variability="continuous"><Real start="32.4" unit="Pa"/></ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="plastic_viscosity" valueReference="3" description="Bingham plastic viscosity eta" causality="input" variability="continuous"><Real start="34" unit="Pa.s"/></ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="density" valueReference="10" description="Mix density" causality="parameter" variability="fixed"><Real start="2310" unit="kg/m3"/></ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="particle_spacing" valueReference="11" description="SPH initial spacing r0: the accuracy/speed knob" causality="parameter" variability="fixed"><Real start="0.01" unit="m"/></ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="dimension" valueReference="12" description="3: full 3D; 2: vertical mid-plane slice, no bars" causality="parameter" variability="fixed"><Integer start="3"/></ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="bars" valueReference="13" description="0, 2 (59 mm gaps) or 3 (41 mm gaps) 12 mm bars" causality="parameter" variability="fixed"><Integer start="2"/></ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="aggregates" valueReference="14" description="Track coarse aggregates >= 8 mm as discrete particles" causality="parameter" variability="fixed"><Boolean start="false"/></ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="seed" valueReference="15" description="Seed of the random particle/aggregate placement" causality="parameter" variability="fixed"><Integer start="1"/></ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="wall_friction" valueReference="16" description="Kinematic friction coefficient mix/steel c_f" causality="parameter" variability="fixed"><Real start="0.55" unit="N.s/m"/></ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="regularisation" valueReference="17" description="Papanastasiou exponent m of Eq. 3.5" causality="parameter" variability="fixed"><Real start="1000" unit="s"/></ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="flow_front" valueReference="20" description="Front position in the horizontal channel, from the gate" causality="output" variability="continuous"><Real unit="m"/></ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="H1" valueReference="21" description="Mean depth at the gate end" causality="output" variability="continuous"><Real unit="m"/></ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="H2" valueReference="22" description="Mean depth at the far end of the channel" causality="output" variability="continuous"><Real unit="m"/></ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="H2_H1" valueReference="23" description="Passing ratio PL = H2/H1" causality="output" variability="continuous"><Real/></ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="t200" valueReference="24" description="Time the front reaches 200 mm from the gate; -1 until reached" causality="output" variability="discrete"><Real unit="s"/></ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="t400" valueReference="25" description="Time the front reaches 400 mm from the gate; -1 until reached" causality="output" variability="discrete"><Real unit="s"/></ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="flow_stopped" valueReference="26" description="True once the flow has come to rest" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="volume_error" valueReference="27" description="Relative change of fluid volume since release (health)" causality="output" variability="continuous"><Real/></ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="kinetic_energy" valueReference="28" description="Kinetic energy of the fluid" causality="output" variability="continuous"><Real unit="J"/></ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="gate_open_fraction" valueReference="29" description="Fraction of the opening the gate has cleared (0 closed, 1 open)" causality="output" variability="continuous"><Real/></ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="agg_passed_ge20" valueReference="30" description="Aggregates >= 20 mm that passed the bars" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="agg_passed_16_20" valueReference="31" description="Aggregates 16-20 mm that passed the bars" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="agg_passed_12_16" valueReference="32" description="Aggregates 12-16 mm that passed the bars" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="agg_passed_8_12" valueReference="33" description="Aggregates 8-12 mm that passed the bars" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="agg_section_ge20" valueReference="40" description="Mean count >= 20 mm cut by sections A-A and B-B" causality="output" variability="continuous"><Real/></ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="agg_section_16_20" valueReference="41" description="Mean count 16-20 mm cut by sections A-A and B-B" causality="output" variability="continuous"><Real/></ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="agg_section_12_16" valueReference="42" description="Mean count 12-16 mm cut by sections A-A and B-B" causality="output" variability="continuous"><Real/></ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="agg_section_8_12" valueReference="43" description="Mean count 8-12 mm cut by sections A-A and B-B" causality="output" variability="continuous"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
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
    </Outputs>
    <InitialUnknowns>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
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
