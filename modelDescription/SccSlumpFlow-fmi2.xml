<?xml version="1.0" encoding="UTF-8"?>
<!-- The FMI 2.0 model description of the SccSlumpFlow FMU (docs/contracts/fmu.md), written by
     `scc-fmu` (its describe option) from the tables of the `slump-flow` apparatus; reviewed and
     committed. A test fails when this file differs from what the tables give. -->
<fmiModelDescription fmiVersion="2.0" modelName="SccSlumpFlow" guid="{87a13da6-8383-4b6e-8062-46d68bc676fe}"
  description="SPH simulation of the slump-flow test (EN 12350-8) and the J-ring (EN 12350-12) of self-compacting concrete, with the cone lifted over a finite time"
  author="libscc" version="0.1.0" generationTool="libscc scc-fmu" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="SccSlumpFlow" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true"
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
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.1"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"><Real unit="s"/></ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="yield_stress" valueReference="1" description="Bingham yield stress tau_y" causality="input" variability="continuous"><Real start="30" unit="Pa"/></ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="plastic_viscosity" valueReference="2" description="Bingham plastic viscosity eta" causality="input" variability="continuous"><Real start="40" unit="Pa.s"/></ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="cone_lift_time" valueReference="3" description="Time the cone takes to rise clear of the concrete (0 = removed at once)" causality="input" variability="continuous"><Real start="2" unit="s"/></ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="density" valueReference="10" description="Mix density" causality="parameter" variability="fixed"><Real start="2310" unit="kg/m3"/></ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="particle_spacing" valueReference="11" description="SPH initial spacing r0: the accuracy/speed knob" causality="parameter" variability="fixed"><Real start="0.01" unit="m"/></ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="j_ring" valueReference="12" description="false: slump flow (EN 12350-8); true: J-ring (EN 12350-12)" causality="parameter" variability="fixed"><Boolean start="false"/></ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="seed" valueReference="13" description="Seed of any random placement" causality="parameter" variability="fixed"><Integer start="1"/></ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="dimension" valueReference="14" description="3: the test (quarter domain); 2: a plane slice through the axis, for quick checks" causality="parameter" variability="fixed"><Integer start="3"/></ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="wall_friction" valueReference="15" description="Kinematic friction coefficient mix/steel c_f" causality="parameter" variability="fixed"><Real start="0.55" unit="N.s/m"/></ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="regularisation" valueReference="16" description="Papanastasiou exponent m of Eq. 3.5" causality="parameter" variability="fixed"><Real start="1000" unit="s"/></ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="spread" valueReference="20" description="Mean of two perpendicular spread diameters (SF, or SF_J with the ring)" causality="output" variability="continuous"><Real unit="m"/></ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="t500" valueReference="21" description="Time from the start of the lift to a 500 mm spread (t500 or t500J); -1 until reached" causality="output" variability="discrete"><Real unit="s"/></ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="flow_stopped" valueReference="22" description="True once the flow has come to rest" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="blocking_step" valueReference="23" description="J-ring blocking step PJ (Eq. 2.3); 0 without the ring" causality="output" variability="continuous"><Real unit="m"/></ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="volume_error" valueReference="24" description="Relative change of fluid volume since release (health)" causality="output" variability="continuous"><Real/></ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="diameter_x" valueReference="25" description="Spread diameter along x" causality="output" variability="continuous"><Real unit="m"/></ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="diameter_y" valueReference="26" description="Spread diameter along y" causality="output" variability="continuous"><Real unit="m"/></ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="centre_height" valueReference="27" description="Height of the concrete at the centre" causality="output" variability="continuous"><Real unit="m"/></ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="kinetic_energy" valueReference="28" description="Kinetic energy of the sample" causality="output" variability="continuous"><Real unit="J"/></ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="spilled_fraction" valueReference="29" description="Concrete run off the plate, as a fraction of the sample" causality="output" variability="continuous"><Real/></ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="cone_lift_fraction" valueReference="30" description="How far the cone has risen, as a fraction of its height (1: clear)" causality="output" variability="continuous"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="12"/>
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
    </Outputs>
    <InitialUnknowns>
      <Unknown index="12"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
