<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="ArmPlant_m16ib"
  guid="{62ca94e1-e70a-20da-78c1-f8e78662df7b}"
  description="Double-integrator plant of robot m16ib"
  generationTool="corobot_safety 0.1.0"
  author="corobot_safety contributors"
  version="0.1.0"
  copyright="Copyright the corobot_safety contributors"
  license="MIT OR Apache-2.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="ArmPlant_m16ib"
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
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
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
      description="commanded acceleration of joint 1"
      causality="input"
      variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable
      name="u[2]"
      valueReference="1"
      description="commanded acceleration of joint 2"
      causality="input"
      variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable
      name="u[3]"
      valueReference="2"
      description="commanded acceleration of joint 3"
      causality="input"
      variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable
      name="u[4]"
      valueReference="3"
      description="commanded acceleration of joint 4"
      causality="input"
      variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable
      name="u[5]"
      valueReference="4"
      description="commanded acceleration of joint 5"
      causality="input"
      variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable
      name="u[6]"
      valueReference="5"
      description="commanded acceleration of joint 6"
      causality="input"
      variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable
      name="q[1]"
      valueReference="6"
      description="position of joint 1"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable
      name="q[2]"
      valueReference="7"
      description="position of joint 2"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable
      name="q[3]"
      valueReference="8"
      description="position of joint 3"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable
      name="q[4]"
      valueReference="9"
      description="position of joint 4"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable
      name="q[5]"
      valueReference="10"
      description="position of joint 5"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable
      name="q[6]"
      valueReference="11"
      description="position of joint 6"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable
      name="dq[1]"
      valueReference="12"
      description="speed of joint 1"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable
      name="dq[2]"
      valueReference="13"
      description="speed of joint 2"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable
      name="dq[3]"
      valueReference="14"
      description="speed of joint 3"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable
      name="dq[4]"
      valueReference="15"
      description="speed of joint 4"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable
      name="dq[5]"
      valueReference="16"
      description="speed of joint 5"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable
      name="dq[6]"
      valueReference="17"
      description="speed of joint 6"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable
      name="q0[1]"
      valueReference="18"
      description="initial position of joint 1"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable
      name="q0[2]"
      valueReference="19"
      description="initial position of joint 2"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" min="0.0" max="3.141592653589793" start="1.5707963267948966"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable
      name="q0[3]"
      valueReference="20"
      description="initial position of joint 3"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable
      name="q0[4]"
      valueReference="21"
      description="initial position of joint 4"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable
      name="q0[5]"
      valueReference="22"
      description="initial position of joint 5"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" min="-1.5707963267948966" max="1.5707963267948966" start="-1.5707963267948966"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable
      name="q0[6]"
      valueReference="23"
      description="initial position of joint 6"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable
      name="dq0[1]"
      valueReference="24"
      description="initial speed of joint 1"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable
      name="dq0[2]"
      valueReference="25"
      description="initial speed of joint 2"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable
      name="dq0[3]"
      valueReference="26"
      description="initial speed of joint 3"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable
      name="dq0[4]"
      valueReference="27"
      description="initial speed of joint 4"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable
      name="dq0[5]"
      valueReference="28"
      description="initial speed of joint 5"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable
      name="dq0[6]"
      valueReference="29"
      description="initial speed of joint 6"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
