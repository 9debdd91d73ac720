<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="ArmPlant_planar2"
  instantiationToken="{aa61001d-2686-1572-e09e-0caa6cb62ab1}"
  description="Rigid-body dynamics plant of robot planar2"
  generationTool="corobot_safety 0.1.0"
  author="corobot_safety contributors"
  version="0.1.0"
  copyright="Copyright the corobot_safety contributors"
  license="MIT OR Apache-2.0"
  variableNamingConvention="flat">
  <CoSimulation
    modelIdentifier="ArmPlant_planar2"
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
      name="u"
      valueReference="10"
      description="applied torque of each joint"
      causality="input"
      variability="continuous"
      unit="N.m"
      start="0.0 0.0">
      <Dimension start="2"/>
    </Float64>
    <Float64
      name="q"
      valueReference="11"
      description="position of each joint"
      causality="output"
      variability="continuous"
      initial="calculated"
      unit="rad">
      <Dimension start="2"/>
    </Float64>
    <Float64
      name="dq"
      valueReference="12"
      description="speed of each joint"
      causality="output"
      variability="continuous"
      initial="calculated"
      unit="rad/s">
      <Dimension start="2"/>
    </Float64>
    <Float64
      name="q0"
      valueReference="13"
      description="initial position of each joint"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="rad"
      min="-3.141592653589793"
      max="3.141592653589793"
      start="0.5 0.8">
      <Dimension start="2"/>
    </Float64>
    <Float64
      name="dq0"
      valueReference="14"
      description="initial speed of each joint"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="rad/s"
      start="0.0 0.0">
      <Dimension start="2"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
  </ModelStructure>
</fmiModelDescription>
