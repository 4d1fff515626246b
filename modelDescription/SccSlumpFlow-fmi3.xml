<?xml version="1.0" encoding="UTF-8"?>
<!-- The FMI 3.0 model description of the SccSlumpFlow FMU (docs/contracts/fmu.md), written by
     `scc-fmu` (its describe option) from the tables of the `slump-flow` apparatus; reviewed and
     committed. A test fails when this file differs from what the tables give.
     Units are given through declared types (TypeDefinitions), which the standard makes
     equivalent to a unit attribute: the `fmi` crate 0.8.0 (fmi-schema 0.8.0) refuses a unit
     attribute on a Float64 variable (docs/FMU.md, "A second importer"). -->
<fmiModelDescription fmiVersion="3.0" modelName="SccSlumpFlow" instantiationToken="{87a13da6-8383-4b6e-8062-46d68bc676fe}"
  description="SPH simulation of the slump-flow test (EN 12350-8) and the J-ring (EN 12350-12) of self-compacting concrete, with the cone lifted over a finite time"
  author="libscc" version="0.1.0" generationTool="libscc scc-fmu" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="SccSlumpFlow" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true"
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
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" declaredType="Time"/>
    <Float64 name="yield_stress" valueReference="1" description="Bingham yield stress tau_y" causality="input" variability="continuous" start="30" declaredType="Stress"/>
    <Float64 name="plastic_viscosity" valueReference="2" description="Bingham plastic viscosity eta" causality="input" variability="continuous" start="40" declaredType="Viscosity"/>
    <Float64 name="cone_lift_time" valueReference="3" description="Time the cone takes to rise clear of the concrete (0 = removed at once)" causality="input" variability="continuous" start="2" declaredType="Time"/>
    <Float64 name="density" valueReference="10" description="Mix density" causality="parameter" variability="fixed" start="2310" declaredType="Density"/>
    <Float64 name="particle_spacing" valueReference="11" description="SPH initial spacing r0: the accuracy/speed knob" causality="parameter" variability="fixed" start="0.01" declaredType="Length"/>
    <Boolean name="j_ring" valueReference="12" description="false: slump flow (EN 12350-8); true: J-ring (EN 12350-12)" causality="parameter" variability="fixed" start="false"/>
    <Int32 name="seed" valueReference="13" description="Seed of any random placement" causality="parameter" variability="fixed" start="1"/>
    <Int32 name="dimension" valueReference="14" description="3: the test (quarter domain); 2: a plane slice through the axis, for quick checks" causality="parameter" variability="fixed" start="3"/>
    <Float64 name="wall_friction" valueReference="15" description="Kinematic friction coefficient mix/steel c_f" causality="parameter" variability="fixed" start="0.55" declaredType="FrictionCoefficient"/>
    <Float64 name="regularisation" valueReference="16" description="Papanastasiou exponent m of Eq. 3.5" causality="parameter" variability="fixed" start="1000" declaredType="Time"/>
    <Float64 name="spread" valueReference="20" description="Mean of two perpendicular spread diameters (SF, or SF_J with the ring)" causality="output" variability="continuous" declaredType="Length"/>
    <Float64 name="t500" valueReference="21" description="Time from the start of the lift to a 500 mm spread (t500 or t500J); -1 until reached" causality="output" variability="discrete" declaredType="Time"/>
    <Boolean name="flow_stopped" valueReference="22" description="True once the flow has come to rest" causality="output" variability="discrete"/>
    <Float64 name="blocking_step" valueReference="23" description="J-ring blocking step PJ (Eq. 2.3); 0 without the ring" causality="output" variability="continuous" declaredType="Length"/>
    <Float64 name="volume_error" valueReference="24" description="Relative change of fluid volume since release (health)" causality="output" variability="continuous"/>
    <Float64 name="diameter_x" valueReference="25" description="Spread diameter along x" causality="output" variability="continuous" declaredType="Length"/>
    <Float64 name="diameter_y" valueReference="26" description="Spread diameter along y" causality="output" variability="continuous" declaredType="Length"/>
    <Float64 name="centre_height" valueReference="27" description="Height of the concrete at the centre" causality="output" variability="continuous" declaredType="Length"/>
    <Float64 name="kinetic_energy" valueReference="28" description="Kinetic energy of the sample" causality="output" variability="continuous" declaredType="Energy"/>
    <Float64 name="spilled_fraction" valueReference="29" description="Concrete run off the plate, as a fraction of the sample" causality="output" variability="continuous"/>
    <Float64 name="cone_lift_fraction" valueReference="30" description="How far the cone has risen, as a fraction of its height (1: clear)" causality="output" variability="continuous"/>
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
  </ModelStructure>
</fmiModelDescription>
