<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Baseline_m16ib"
  instantiationToken="{c6a2f661-c284-5796-c8e8-cfee9333b07f}"
  description="Baseline (efficiency) controller of robot m16ib"
  generationTool="corobot_safety 0.1.0"
  author="corobot_safety contributors"
  version="0.1.0"
  copyright="Copyright the corobot_safety contributors"
  license="MIT OR Apache-2.0"
  variableNamingConvention="flat">
  <CoSimulation
    modelIdentifier="Baseline_m16ib"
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
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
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
      start="0.0 0.0 0.0 0.0 0.0 0.0">
      <Dimension start="6"/>
    </Float64>
    <Float64
      name="dq"
      valueReference="11"
      description="measured speed of each joint"
      causality="input"
      variability="continuous"
      unit="rad/s"
      start="0.0 0.0 0.0 0.0 0.0 0.0">
      <Dimension start="6"/>
    </Float64>
    <Float64
      name="u_ref"
      valueReference="12"
      description="baseline acceleration of each joint"
      causality="output"
      variability="continuous"
      initial="calculated"
      unit="rad/s2">
      <Dimension start="6"/>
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
      start="16.0"/>
    <Float64
      name="Kd"
      valueReference="14"
      description="derivative gain of the joint loop"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="1/s"
      min="0.0"
      start="8.0"/>
    <Float64
      name="q_d"
      valueReference="15"
      description="desired position of each joint"
      causality="output"
      variability="continuous"
      initial="calculated"
      unit="rad">
      <Dimension start="6"/>
    </Float64>
    <Float64
      name="tracking_error"
      valueReference="16"
      description="distance of the tool point from the desired path point"
      causality="output"
      variability="continuous"
      initial="calculated"
      unit="m"/>
    <Float64
      name="path_center"
      valueReference="17"
      description="x, y, z coordinates of the centre of the tool circle (world frame)"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="m"
      start="0.9 0.0 1.0">
      <Dimension start="3"/>
    </Float64>
    <Float64
      name="path_radius"
      valueReference="18"
      description="radius of the horizontal tool circle"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="m"
      min="0.0"
      max="10.0"
      start="0.4"/>
    <Float64
      name="path_period"
      valueReference="19"
      description="time of one loop of the tool circle"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="s"
      min="0.1"
      max="600.0"
      start="8.0"/>
    <Float64
      name="lead_in_time"
      valueReference="20"
      description="time to blend from the home posture onto the circle"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="s"
      min="0.0"
      max="600.0"
      start="3.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="12" dependencies="10 11" dependenciesKind="dependent dependent"/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies="10" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="16"/>
  </ModelStructure>
</fmiModelDescription>
