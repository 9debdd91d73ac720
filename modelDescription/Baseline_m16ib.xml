<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Baseline_m16ib"
  guid="{c6a2f661-c284-5796-c8e8-cfee9333b07f}"
  description="Baseline (efficiency) controller of robot m16ib"
  generationTool="corobot_safety 0.1.0"
  author="corobot_safety contributors"
  version="0.1.0"
  copyright="Copyright the corobot_safety contributors"
  license="MIT OR Apache-2.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="Baseline_m16ib"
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
      name="q[3]"
      valueReference="2"
      description="measured position of joint 3"
      causality="input"
      variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable
      name="q[4]"
      valueReference="3"
      description="measured position of joint 4"
      causality="input"
      variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable
      name="q[5]"
      valueReference="4"
      description="measured position of joint 5"
      causality="input"
      variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable
      name="q[6]"
      valueReference="5"
      description="measured position of joint 6"
      causality="input"
      variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable
      name="dq[1]"
      valueReference="6"
      description="measured speed of joint 1"
      causality="input"
      variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable
      name="dq[2]"
      valueReference="7"
      description="measured speed of joint 2"
      causality="input"
      variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable
      name="dq[3]"
      valueReference="8"
      description="measured speed of joint 3"
      causality="input"
      variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable
      name="dq[4]"
      valueReference="9"
      description="measured speed of joint 4"
      causality="input"
      variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable
      name="dq[5]"
      valueReference="10"
      description="measured speed of joint 5"
      causality="input"
      variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable
      name="dq[6]"
      valueReference="11"
      description="measured speed of joint 6"
      causality="input"
      variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable
      name="u_ref[1]"
      valueReference="12"
      description="baseline acceleration of joint 1"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable
      name="u_ref[2]"
      valueReference="13"
      description="baseline acceleration of joint 2"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable
      name="u_ref[3]"
      valueReference="14"
      description="baseline acceleration of joint 3"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable
      name="u_ref[4]"
      valueReference="15"
      description="baseline acceleration of joint 4"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable
      name="u_ref[5]"
      valueReference="16"
      description="baseline acceleration of joint 5"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable
      name="u_ref[6]"
      valueReference="17"
      description="baseline acceleration of joint 6"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable
      name="Kp"
      valueReference="18"
      description="proportional gain of the joint loop"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1/s2" min="0.0" start="16.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable
      name="Kd"
      valueReference="19"
      description="derivative gain of the joint loop"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1/s" min="0.0" start="8.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable
      name="q_d[1]"
      valueReference="20"
      description="desired position of joint 1"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable
      name="q_d[2]"
      valueReference="21"
      description="desired position of joint 2"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable
      name="q_d[3]"
      valueReference="22"
      description="desired position of joint 3"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable
      name="q_d[4]"
      valueReference="23"
      description="desired position of joint 4"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable
      name="q_d[5]"
      valueReference="24"
      description="desired position of joint 5"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable
      name="q_d[6]"
      valueReference="25"
      description="desired position of joint 6"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable
      name="tracking_error"
      valueReference="26"
      description="distance of the tool point from the desired path point"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable
      name="path_center[1]"
      valueReference="27"
      description="x coordinate of the centre of the tool circle (world frame)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" start="0.9"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable
      name="path_center[2]"
      valueReference="28"
      description="y coordinate of the centre of the tool circle (world frame)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable
      name="path_center[3]"
      valueReference="29"
      description="z coordinate of the centre of the tool circle (world frame)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" start="1.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable
      name="path_radius"
      valueReference="30"
      description="radius of the horizontal tool circle"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" max="10.0" start="0.4"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable
      name="path_period"
      valueReference="31"
      description="time of one loop of the tool circle"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="s" min="0.1" max="600.0" start="8.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable
      name="lead_in_time"
      valueReference="32"
      description="time to blend from the home posture onto the circle"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="s" min="0.0" max="600.0" start="3.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="13" dependencies="1 7" dependenciesKind="dependent dependent"/>
      <Unknown index="14" dependencies="2 8" dependenciesKind="dependent dependent"/>
      <Unknown index="15" dependencies="3 9" dependenciesKind="dependent dependent"/>
      <Unknown index="16" dependencies="4 10" dependenciesKind="dependent dependent"/>
      <Unknown index="17" dependencies="5 11" dependenciesKind="dependent dependent"/>
      <Unknown index="18" dependencies="6 12" dependenciesKind="dependent dependent"/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies="1 2 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
