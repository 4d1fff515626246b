<?xml version="1.0" encoding="UTF-8"?>
<!-- The FMI 3.0 model description of the SccLBox FMU (docs/contracts/fmu.md), written by
     `scc-fmu` (its describe option) from the tables of the `lbox` apparatus; reviewed and
     committed. A test fails when this file differs from what the tables give.
     Units are given through declared types (TypeDefinitions), which the standard makes
     equivalent to a unit attribute: the `fmi` crate 0.8.0 (fmi-schema 0.8.0) refuses a unit
     attribute on a Float64 variable (docs/FMU.md, "A second importer"). -->
<fmiModelDescription fmiVersion="3.0" modelName="SccLBox" instantiationToken="{3611ccbe-84be-47bd-9c0b-5c833a9127fa}"
  description="SPH simulation of the L-box test of self-compacting concrete (AL-Rubaye, Ch. 7), with the gate lifted over a finite time"
  author="libscc" version="0.1.0" generationTool="libscc scc-fmu" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="SccLBox" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true"
    canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true"
    providesDirectionalDerivatives="false" providesAdjointDerivatives="false" hasEventMode="false"
    canReturnEarlyAfterIntermediateUpdate="true" providesIntermediateUpdate="true" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="Pa"><BaseUnit kg="1" m="-1" s="-2"/></Unit>
    <Unit name="Pa.s"><BaseUnit kg="1" m="-1" s="-1"/></Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="J"><BaseUnit kg="1" m="2" s="-2"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Time" unit="s"/>
    <Float64Type name="Stress" unit="Pa"/>
    <Float64Type name="Viscosity" unit="Pa.s"/>
    <Float64Type name="Density" unit="kg/m3"/>
    <Float64Type name="Length" unit="m"/>
    <Float64Type name="FrictionCoefficient" unit="N.s/m"/>
    <Float64Type name="Energy" unit="J"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Progress of the simulation: initialisation, steps, flow milestones"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusDiscard" description="Steps the model could not complete"/>
    <Category name="logStatusError" description="Refused calls and failures, with the reason"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="0.05"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" declaredType="Time"/>
    <Float64 name="gate_lift_time" valueReference="1" description="Time the gate takes to rise fully (0 = instantaneous)" causality="input" variability="continuous" start="1" declaredType="Time"/>
    <Float64 name="yield_stress" valueReference="2" description="Bingham yield stress tau_y" causality="input" variability="continuous" start="32.4" declaredType="Stress"/>
    <Float64 name="plastic_viscosity" valueReference="3" description="Bingham plastic viscosity eta" causality="input" variability="continuous" start="34" declaredType="Viscosity"/>
    <Float64 name="density" valueReference="10" description="Mix density" causality="parameter" variability="fixed" start="2310" declaredType="Density"/>
    <Float64 name="particle_spacing" valueReference="11" description="SPH initial spacing r0: the accuracy/speed knob" causality="parameter" variability="fixed" start="0.01" declaredType="Length"/>
    <Int32 name="dimension" valueReference="12" description="3: full 3D; 2: vertical mid-plane slice, no bars" causality="parameter" variability="fixed" start="3"/>
    <Int32 name="bars" valueReference="13" description="0, 2 (59 mm gaps) or 3 (41 mm gaps) 12 mm bars" causality="parameter" variability="fixed" start="2"/>
    <Boolean name="aggregates" valueReference="14" description="Track coarse aggregates >= 8 mm as discrete particles" causality="parameter" variability="fixed" start="false"/>
    <Int32 name="seed" valueReference="15" description="Seed of the random particle/aggregate placement" causality="parameter" variability="fixed" start="1"/>
    <Float64 name="wall_friction" valueReference="16" description="Kinematic friction coefficient mix/steel c_f" causality="parameter" variability="fixed" start="0.55" declaredType="FrictionCoefficient"/>
    <Float64 name="regularisation" valueReference="17" description="Papanastasiou exponent m of Eq. 3.5" causality="parameter" variability="fixed" start="1000" declaredType="Time"/>
    <Float64 name="flow_front" valueReference="20" description="Front position in the horizontal channel, from the gate" causality="output" variability="continuous" declaredType="Length"/>
    <Float64 name="H1" valueReference="21" description="Mean depth at the gate end" causality="output" variability="continuous" declaredType="Length"/>
    <Float64 name="H2" valueReference="22" description="Mean depth at the far end of the channel" causality="output" variability="continuous" declaredType="Length"/>
    <Float64 name="H2_H1" valueReference="23" description="Passing ratio PL = H2/H1" causality="output" variability="continuous"/>
    <Float64 name="t200" valueReference="24" description="Time the front reaches 200 mm from the gate; -1 until reached" causality="output" variability="discrete" declaredType="Time"/>
    <Float64 name="t400" valueReference="25" description="Time the front reaches 400 mm from the gate; -1 until reached" causality="output" variability="discrete" declaredType="Time"/>
    <Boolean name="flow_stopped" valueReference="26" description="True once the flow has come to rest" causality="output" variability="discrete"/>
    <Float64 name="volume_error" valueReference="27" description="Relative change of fluid volume since release (health)" causality="output" variability="continuous"/>
    <Float64 name="kinetic_energy" valueReference="28" description="Kinetic energy of the fluid" causality="output" variability="continuous" declaredType="Energy"/>
    <Float64 name="gate_open_fraction" valueReference="29" description="Fraction of the opening the gate has cleared (0 closed, 1 open)" causality="output" variability="continuous"/>
    <Int32 name="agg_passed_ge20" valueReference="30" description="Aggregates >= 20 mm that passed the bars" causality="output" variability="discrete"/>
    <Int32 name="agg_passed_16_20" valueReference="31" description="Aggregates 16-20 mm that passed the bars" causality="output" variability="discrete"/>
    <Int32 name="agg_passed_12_16" valueReference="32" description="Aggregates 12-16 mm that passed the bars" causality="output" variability="discrete"/>
    <Int32 name="agg_passed_8_12" valueReference="33" description="Aggregates 8-12 mm that passed the bars" causality="output" variability="discrete"/>
    <Float64 name="agg_section_ge20" valueReference="40" description="Mean count >= 20 mm cut by sections A-A and B-B" causality="output" variability="continuous"/>
    <Float64 name="agg_section_16_20" valueReference="41" description="Mean count 16-20 mm cut by sections A-A and B-B" causality="output" variability="continuous"/>
    <Float64 name="agg_section_12_16" valueReference="42" description="Mean count 12-16 mm cut by sections A-A and B-B" causality="output" variability="continuous"/>
    <Float64 name="agg_section_8_12" valueReference="43" description="Mean count 8-12 mm cut by sections A-A and B-B" causality="output" variability="continuous"/>
    <Int32 name="agg_passed" valueReference="100" description="Aggregates per class that passed the bars" causality="output" variability="discrete"><Dimension start="4"/></Int32>
    <Float64 name="agg_section" valueReference="101" description="Mean count per class cut by sections A-A and B-B" causality="output" variability="continuous"><Dimension start="4"/></Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="20"/>
    <Output valueReference="21"/>
    <Output valueReference="22"/>
    <Output valueReference="23"/>
    <Output valueReference="24"/>
    <Output valueReference="25"/>
    <Output valueReference="26"/>
    <Output valueReference="27"/>
    <Output valueReference="28"/>
    <Output valueReference="29"/>
    <Output valueReference="30"/>
    <Output valueReference="31"/>
    <Output valueReference="32"/>
    <Output valueReference="33"/>
    <Output valueReference="40"/>
    <Output valueReference="41"/>
    <Output valueReference="42"/>
    <Output valueReference="43"/>
    <Output valueReference="100"/>
    <Output valueReference="101"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
    <InitialUnknown valueReference="27"/>
    <InitialUnknown valueReference="28"/>
    <InitialUnknown valueReference="29"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="31"/>
    <InitialUnknown valueReference="32"/>
    <InitialUnknown valueReference="33"/>
    <InitialUnknown valueReference="40"/>
    <InitialUnknown valueReference="41"/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="43"/>
    <InitialUnknown valueReference="100"/>
    <InitialUnknown valueReference="101"/>
  </ModelStructure>
</fmiModelDescription>
