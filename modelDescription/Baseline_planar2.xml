<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Baseline_planar2"
  guid="{e5d29ded-383f-3f56-eb47-0f600710437d}"
  description="Baseline (efficiency) controller of robot planar2"
  generationTool="corobot_safety 0.1.0"
  author="corobot_safety contributors"
  version="0.1.0"
  copyright="Copyright the corobot_safety contributors"
  license="MIT OR Apache-2.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="Baseline_planar2"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>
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
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: the model continues but the user should look"/>
    <Category name="logStatusError" description="Errors: rejected calls, arguments and values"/>
    <Category name="logAll" description="Everything else (debug)"/>
    <Category name="logSafetyIntervention" description="The safety controller modified the control or changed its status"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stepSize="0.05"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable
      name="q[1]"
      valueReference="0"
      description="measured position of joint 1"
      causality="input"
      variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable
      name="q[2]"
      valueReference="1"
      description="measured position of joint 2"
      causality="input"
      variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable
      name="dq[1]"
      valueReference="2"
      description="measured speed of joint 1"
      causality="input"
      variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable
      name="dq[2]"
      valueReference="3"
      description="measured speed of joint 2"
      causality="input"
      variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable
      name="u_ref[1]"
      valueReference="4"
      description="baseline torque of joint 1"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable
      name="u_ref[2]"
      valueReference="5"
      description="baseline torque of joint 2"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable
      name="Kp"
      valueReference="6"
      description="proportional gain of the joint loop"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1/s2" min="0.0" start="9.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable
      name="Kd"
      valueReference="7"
      description="derivative gain of the joint loop"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1/s" min="0.0" start="6.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable
      name="goal[1]"
      valueReference="8"
      description="current goal position of joint 1"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable
      name="goal[2]"
      valueReference="9"
      description="current goal position of joint 2"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable
      name="goal_index"
      valueReference="0"
      description="index of the current goal in the goal sequence (0-based)"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Integer min="0" max="2147483647"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable
      name="goal_seed"
      valueReference="1"
      description="seed of the deterministic goal sequence"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Integer min="-2147483648" max="2147483647" start="1"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable
      name="goal_tolerance"
      valueReference="10"
      description="a goal is reached when every joint is this close to it"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" min="0.0" start="0.02"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable
      name="speed_tolerance"
      valueReference="11"
      description="and every joint is slower than this"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" min="0.0" start="0.05"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="6" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="9" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="10" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="11" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
