<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Human_disk"
  instantiationToken="{5b091bef-7a34-94b9-b467-62a0ba4c70b2}"
  description="Human motion source disk"
  generationTool="corobot_safety 0.1.0"
  author="corobot_safety contributors"
  version="0.1.0"
  copyright="Copyright the corobot_safety contributors"
  license="MIT OR Apache-2.0"
  variableNamingConvention="flat">
  <CoSimulation
    modelIdentifier="Human_disk"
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
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="Scenario" description="scripted motion of the human source">
      <Item name="ellipse" value="1" description="walk an ellipse with semi-axes (2 radius, radius) at 0.4 rad/s"/>
      <Item name="approach" value="2" description="walk up at 1.6 m/s, stop at arm&apos;s length, reach in, turn and leave"/>
      <Item name="random_goals" value="3" description="walk to random goals around the centre (seed)"/>
      <Item name="replay" value="4" description="replay the CSV file replay_file (time,x,y,yaw[,arm_reach])"/>
    </EnumerationType>
  </TypeDefinitions>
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
      name="human_a"
      valueReference="10"
      description="x, y, z of endpoint a of each capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated"
      unit="m">
      <Dimension start="1"/>
      <Dimension start="3"/>
    </Float64>
    <Float64
      name="human_b"
      valueReference="11"
      description="x, y, z of endpoint b of each capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated"
      unit="m">
      <Dimension start="1"/>
      <Dimension start="3"/>
    </Float64>
    <Float64
      name="human_va"
      valueReference="12"
      description="x, y, z of the velocity of endpoint a of each capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated"
      unit="m/s">
      <Dimension start="1"/>
      <Dimension start="3"/>
    </Float64>
    <Float64
      name="human_vb"
      valueReference="13"
      description="x, y, z of the velocity of endpoint b of each capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated"
      unit="m/s">
      <Dimension start="1"/>
      <Dimension start="3"/>
    </Float64>
    <Enumeration
      name="scenario"
      valueReference="14"
      description="scripted motion: 1 ellipse, 2 approach, 3 random_goals, 4 replay"
      causality="parameter"
      variability="fixed"
      initial="exact"
      declaredType="Scenario"
      min="1"
      max="4"
      start="1"/>
    <Int32
      name="seed"
      valueReference="15"
      description="seed of scenario 3 (random_goals)"
      causality="parameter"
      variability="fixed"
      initial="exact"
      min="0"
      max="2147483647"
      start="1"/>
    <String
      name="replay_file"
      valueReference="16"
      description="CSV file replayed by scenario 4 (replay): header time,x,y,yaw[,arm_reach]; world coordinates"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Start value=""/>
    </String>
    <Float64
      name="center_x"
      valueReference="17"
      description="x of the centre of the scripted motion"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="m"
      min="-1000.0"
      max="1000.0"
      start="-0.3"/>
    <Float64
      name="center_y"
      valueReference="18"
      description="y of the centre of the scripted motion"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="m"
      min="-1000.0"
      max="1000.0"
      start="-0.3"/>
    <Float64
      name="radius"
      valueReference="19"
      description="size of the ellipse scenario: semi-axes (2 radius, radius)"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="m"
      min="0.0"
      max="1000.0"
      start="0.35"/>
    <Float64
      name="speed"
      valueReference="20"
      description="peak walking speed of scenario 3 (random_goals)"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="m/s"
      min="0.0"
      max="15.0"
      start="0.5"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
  </ModelStructure>
</fmiModelDescription>
