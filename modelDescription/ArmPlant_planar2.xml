<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="ArmPlant_planar2"
  guid="{aa61001d-2686-1572-e09e-0caa6cb62ab1}"
  description="Rigid-body dynamics plant of robot planar2"
  generationTool="corobot_safety 0.1.0"
  author="corobot_safety contributors"
  version="0.1.0"
  copyright="Copyright the corobot_safety contributors"
  license="MIT OR Apache-2.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="ArmPlant_planar2"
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
      name="u[1]"
      valueReference="0"
      description="applied torque of joint 1"
      causality="input"
      variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable
      name="u[2]"
      valueReference="1"
      description="applied torque of joint 2"
      causality="input"
      variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable
      name="q[1]"
      valueReference="2"
      description="position of joint 1"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable
      name="q[2]"
      valueReference="3"
      description="position of joint 2"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable
      name="dq[1]"
      valueReference="4"
      description="speed of joint 1"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable
      name="dq[2]"
      valueReference="5"
      description="speed of joint 2"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable
      name="q0[1]"
      valueReference="6"
      description="initial position of joint 1"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.5"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable
      name="q0[2]"
      valueReference="7"
      description="initial position of joint 2"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.8"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable
      name="dq0[1]"
      valueReference="8"
      description="initial speed of joint 1"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable
      name="dq0[2]"
      valueReference="9"
      description="initial speed of joint 2"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
