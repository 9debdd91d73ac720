<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Human_disk"
  guid="{5b091bef-7a34-94b9-b467-62a0ba4c70b2}"
  description="Human motion source disk"
  generationTool="corobot_safety 0.1.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="Human_disk"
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
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Scenario" description="scripted motion of the human source">
      <Enumeration>
        <Item name="ellipse" value="1" description="walk an ellipse with semi-axes (2 radius, radius) at 0.4 rad/s"/>
        <Item name="approach" value="2" description="walk up at 1.6 m/s, stop at arm&apos;s length, reach in, turn and leave"/>
        <Item name="random_goals" value="3" description="walk to random goals around the centre (seed)"/>
        <Item name="replay" value="4" description="replay the CSV file replay_file (time,x,y,yaw[,arm_reach])"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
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
      name="human[1].a[1]"
      valueReference="0"
      description="x of endpoint a of the disk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable
      name="human[1].a[2]"
      valueReference="1"
      description="y of endpoint a of the disk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable
      name="human[1].a[3]"
      valueReference="2"
      description="z of endpoint a of the disk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable
      name="human[1].b[1]"
      valueReference="3"
      description="x of endpoint b of the disk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable
      name="human[1].b[2]"
      valueReference="4"
      description="y of endpoint b of the disk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable
      name="human[1].b[3]"
      valueReference="5"
      description="z of endpoint b of the disk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable
      name="human[1].va[1]"
      valueReference="6"
      description="x of the velocity of endpoint a of the disk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable
      name="human[1].va[2]"
      valueReference="7"
      description="y of the velocity of endpoint a of the disk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable
      name="human[1].va[3]"
      valueReference="8"
      description="z of the velocity of endpoint a of the disk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable
      name="human[1].vb[1]"
      valueReference="9"
      description="x of the velocity of endpoint b of the disk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable
      name="human[1].vb[2]"
      valueReference="10"
      description="y of the velocity of endpoint b of the disk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable
      name="human[1].vb[3]"
      valueReference="11"
      description="z of the velocity of endpoint b of the disk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable
      name="scenario"
      valueReference="0"
      description="scripted motion: 1 ellipse, 2 approach, 3 random_goals, 4 replay"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Enumeration declaredType="Scenario" min="1" max="4" start="1"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable
      name="seed"
      valueReference="1"
      description="seed of scenario 3 (random_goals)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable
      name="replay_file"
      valueReference="0"
      description="CSV file replayed by scenario 4 (replay): header time,x,y,yaw[,arm_reach]; world coordinates"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable
      name="center_x"
      valueReference="12"
      description="x of the centre of the scripted motion"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="-1000.0" max="1000.0" start="-0.3"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable
      name="center_y"
      valueReference="13"
      description="y of the centre of the scripted motion"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="-1000.0" max="1000.0" start="-0.3"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable
      name="radius"
      valueReference="14"
      description="size of the ellipse scenario: semi-axes (2 radius, radius)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" max="1000.0" start="0.35"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable
      name="speed"
      valueReference="15"
      description="peak walking speed of scenario 3 (random_goals)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m/s" min="0.0" max="15.0" start="0.5"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
