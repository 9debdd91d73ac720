<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Baseline_planar2"
  instantiationToken="{e5d29ded-383f-3f56-eb47-0f600710437d}"
  description="Baseline (efficiency) controller of robot planar2"
  generationTool="corobot_safety 0.1.0"
  author="corobot_safety contributors"
  version="0.1.0"
  copyright="Copyright the corobot_safety contributors"
  license="MIT OR Apache-2.0"
  variableNamingConvention="flat">
  <CoSimulation
    modelIdentifier="Baseline_planar2"
    needsExecutionTool="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    providesDirectionalDerivatives="false"
    providesAdjointDerivatives="false"
    providesPerElementDependencies="false"
    canHandleVariableCommunicationStepSize="true"
    maxOutputDerivativeOrder="0"
    providesIntermediateUpdate="false"
    mightReturnEarlyFromDoStep="false"
    canReturnEarlyAfterIntermediateUpdate="false"
    hasEventMode="false"
    providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: the model continues but the user should look"/>
    <Category name="logStatusError" description="Errors: rejected calls, arguments and values"/>
    <Category name="logAll" description="Everything else (debug)"/>
    <Category name="logSafetyIntervention" description="The safety controller modified the control or changed its status"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stepSize="0.05"/>
  <ModelVariables>
    <Float64
      name="time"
      valueReference="0"
      description="simulation time"
      causality="independent"
      variability="continuous"
      unit="s"/>
    <Float64
      name="q"
      valueReference="10"
      description="measured position of each joint"
      causality="input"
      variability="continuous"
      unit="rad"
      start="0.0 0.0">
      <Dimension start="2"/>
    </Float64>
    <Float64
      name="dq"
      valueReference="11"
      description="measured speed of each joint"
      causality="input"
      variability="continuous"
      unit="rad/s"
      start="0.0 0.0">
      <Dimension start="2"/>
    </Float64>
    <Float64
      name="u_ref"
      valueReference="12"
      description="baseline torque of each joint"
      causality="output"
      variability="continuous"
      initial="calculated"
      unit="N.m">
      <Dimension start="2"/>
    </Float64>
    <Float64
      name="Kp"
      valueReference="13"
      description="proportional gain of the joint loop"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="1/s2"
      min="0.0"
      start="9.0"/>
    <Float64
      name="Kd"
      valueReference="14"
      description="derivative gain of the joint loop"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="1/s"
      min="0.0"
      start="6.0"/>
    <Float64
      name="goal"
      valueReference="15"
      description="current goal position of each joint"
      causality="output"
      variability="discrete"
      initial="calculated"
      unit="rad">
      <Dimension start="2"/>
    </Float64>
    <Int32
      name="goal_index"
      valueReference="16"
      description="index of the current goal in the goal sequence (0-based)"
      causality="output"
      variability="discrete"
      initial="calculated"
      min="0"
      max="2147483647"/>
    <Int32
      name="goal_seed"
      valueReference="17"
      description="seed of the deterministic goal sequence"
      causality="parameter"
      variability="fixed"
      initial="exact"
      min="-2147483648"
      max="2147483647"
      start="1"/>
    <Float64
      name="goal_tolerance"
      valueReference="18"
      description="a goal is reached when every joint is this close to it"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="rad"
      min="0.0"
      start="0.02"/>
    <Float64
      name="speed_tolerance"
      valueReference="19"
      description="and every joint is slower than this"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="rad/s"
      min="0.0"
      start="0.05"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="12" dependencies="10 11" dependenciesKind="dependent dependent"/>
    <Output valueReference="15" dependencies="10 11" dependenciesKind="dependent dependent"/>
    <Output valueReference="16" dependencies="10 11" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="16"/>
  </ModelStructure>
</fmiModelDescription>
