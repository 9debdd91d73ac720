<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Human_body10"
  guid="{892cd6a7-4d07-9c98-58ca-b4868a8e2587}"
  description="Human motion source body10"
  generationTool="corobot_safety 0.1.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="Human_body10"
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
      description="x of endpoint a of the head capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable
      name="human[1].a[2]"
      valueReference="1"
      description="y of endpoint a of the head capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable
      name="human[1].a[3]"
      valueReference="2"
      description="z of endpoint a of the head capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable
      name="human[1].b[1]"
      valueReference="3"
      description="x of endpoint b of the head capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable
      name="human[1].b[2]"
      valueReference="4"
      description="y of endpoint b of the head capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable
      name="human[1].b[3]"
      valueReference="5"
      description="z of endpoint b of the head capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable
      name="human[1].va[1]"
      valueReference="6"
      description="x of the velocity of endpoint a of the head capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable
      name="human[1].va[2]"
      valueReference="7"
      description="y of the velocity of endpoint a of the head capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable
      name="human[1].va[3]"
      valueReference="8"
      description="z of the velocity of endpoint a of the head capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable
      name="human[1].vb[1]"
      valueReference="9"
      description="x of the velocity of endpoint b of the head capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable
      name="human[1].vb[2]"
      valueReference="10"
      description="y of the velocity of endpoint b of the head capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable
      name="human[1].vb[3]"
      valueReference="11"
      description="z of the velocity of endpoint b of the head capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable
      name="human[2].a[1]"
      valueReference="12"
      description="x of endpoint a of the trunk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable
      name="human[2].a[2]"
      valueReference="13"
      description="y of endpoint a of the trunk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable
      name="human[2].a[3]"
      valueReference="14"
      description="z of endpoint a of the trunk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable
      name="human[2].b[1]"
      valueReference="15"
      description="x of endpoint b of the trunk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable
      name="human[2].b[2]"
      valueReference="16"
      description="y of endpoint b of the trunk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable
      name="human[2].b[3]"
      valueReference="17"
      description="z of endpoint b of the trunk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable
      name="human[2].va[1]"
      valueReference="18"
      description="x of the velocity of endpoint a of the trunk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable
      name="human[2].va[2]"
      valueReference="19"
      description="y of the velocity of endpoint a of the trunk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable
      name="human[2].va[3]"
      valueReference="20"
      description="z of the velocity of endpoint a of the trunk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable
      name="human[2].vb[1]"
      valueReference="21"
      description="x of the velocity of endpoint b of the trunk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable
      name="human[2].vb[2]"
      valueReference="22"
      description="y of the velocity of endpoint b of the trunk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable
      name="human[2].vb[3]"
      valueReference="23"
      description="z of the velocity of endpoint b of the trunk capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable
      name="human[3].a[1]"
      valueReference="24"
      description="x of endpoint a of the right upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable
      name="human[3].a[2]"
      valueReference="25"
      description="y of endpoint a of the right upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable
      name="human[3].a[3]"
      valueReference="26"
      description="z of endpoint a of the right upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable
      name="human[3].b[1]"
      valueReference="27"
      description="x of endpoint b of the right upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable
      name="human[3].b[2]"
      valueReference="28"
      description="y of endpoint b of the right upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable
      name="human[3].b[3]"
      valueReference="29"
      description="z of endpoint b of the right upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable
      name="human[3].va[1]"
      valueReference="30"
      description="x of the velocity of endpoint a of the right upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable
      name="human[3].va[2]"
      valueReference="31"
      description="y of the velocity of endpoint a of the right upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable
      name="human[3].va[3]"
      valueReference="32"
      description="z of the velocity of endpoint a of the right upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable
      name="human[3].vb[1]"
      valueReference="33"
      description="x of the velocity of endpoint b of the right upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable
      name="human[3].vb[2]"
      valueReference="34"
      description="y of the velocity of endpoint b of the right upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable
      name="human[3].vb[3]"
      valueReference="35"
      description="z of the velocity of endpoint b of the right upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable
      name="human[4].a[1]"
      valueReference="36"
      description="x of endpoint a of the right forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable
      name="human[4].a[2]"
      valueReference="37"
      description="y of endpoint a of the right forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable
      name="human[4].a[3]"
      valueReference="38"
      description="z of endpoint a of the right forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable
      name="human[4].b[1]"
      valueReference="39"
      description="x of endpoint b of the right forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable
      name="human[4].b[2]"
      valueReference="40"
      description="y of endpoint b of the right forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable
      name="human[4].b[3]"
      valueReference="41"
      description="z of endpoint b of the right forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable
      name="human[4].va[1]"
      valueReference="42"
      description="x of the velocity of endpoint a of the right forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable
      name="human[4].va[2]"
      valueReference="43"
      description="y of the velocity of endpoint a of the right forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable
      name="human[4].va[3]"
      valueReference="44"
      description="z of the velocity of endpoint a of the right forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable
      name="human[4].vb[1]"
      valueReference="45"
      description="x of the velocity of endpoint b of the right forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable
      name="human[4].vb[2]"
      valueReference="46"
      description="y of the velocity of endpoint b of the right forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable
      name="human[4].vb[3]"
      valueReference="47"
      description="z of the velocity of endpoint b of the right forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable
      name="human[5].a[1]"
      valueReference="48"
      description="x of endpoint a of the left upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable
      name="human[5].a[2]"
      valueReference="49"
      description="y of endpoint a of the left upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable
      name="human[5].a[3]"
      valueReference="50"
      description="z of endpoint a of the left upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable
      name="human[5].b[1]"
      valueReference="51"
      description="x of endpoint b of the left upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable
      name="human[5].b[2]"
      valueReference="52"
      description="y of endpoint b of the left upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable
      name="human[5].b[3]"
      valueReference="53"
      description="z of endpoint b of the left upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable
      name="human[5].va[1]"
      valueReference="54"
      description="x of the velocity of endpoint a of the left upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable
      name="human[5].va[2]"
      valueReference="55"
      description="y of the velocity of endpoint a of the left upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable
      name="human[5].va[3]"
      valueReference="56"
      description="z of the velocity of endpoint a of the left upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable
      name="human[5].vb[1]"
      valueReference="57"
      description="x of the velocity of endpoint b of the left upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable
      name="human[5].vb[2]"
      valueReference="58"
      description="y of the velocity of endpoint b of the left upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable
      name="human[5].vb[3]"
      valueReference="59"
      description="z of the velocity of endpoint b of the left upper arm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable
      name="human[6].a[1]"
      valueReference="60"
      description="x of endpoint a of the left forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable
      name="human[6].a[2]"
      valueReference="61"
      description="y of endpoint a of the left forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable
      name="human[6].a[3]"
      valueReference="62"
      description="z of endpoint a of the left forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable
      name="human[6].b[1]"
      valueReference="63"
      description="x of endpoint b of the left forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable
      name="human[6].b[2]"
      valueReference="64"
      description="y of endpoint b of the left forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable
      name="human[6].b[3]"
      valueReference="65"
      description="z of endpoint b of the left forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable
      name="human[6].va[1]"
      valueReference="66"
      description="x of the velocity of endpoint a of the left forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable
      name="human[6].va[2]"
      valueReference="67"
      description="y of the velocity of endpoint a of the left forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable
      name="human[6].va[3]"
      valueReference="68"
      description="z of the velocity of endpoint a of the left forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable
      name="human[6].vb[1]"
      valueReference="69"
      description="x of the velocity of endpoint b of the left forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable
      name="human[6].vb[2]"
      valueReference="70"
      description="y of the velocity of endpoint b of the left forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable
      name="human[6].vb[3]"
      valueReference="71"
      description="z of the velocity of endpoint b of the left forearm capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable
      name="human[7].a[1]"
      valueReference="72"
      description="x of endpoint a of the right thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable
      name="human[7].a[2]"
      valueReference="73"
      description="y of endpoint a of the right thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable
      name="human[7].a[3]"
      valueReference="74"
      description="z of endpoint a of the right thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable
      name="human[7].b[1]"
      valueReference="75"
      description="x of endpoint b of the right thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable
      name="human[7].b[2]"
      valueReference="76"
      description="y of endpoint b of the right thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable
      name="human[7].b[3]"
      valueReference="77"
      description="z of endpoint b of the right thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable
      name="human[7].va[1]"
      valueReference="78"
      description="x of the velocity of endpoint a of the right thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable
      name="human[7].va[2]"
      valueReference="79"
      description="y of the velocity of endpoint a of the right thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable
      name="human[7].va[3]"
      valueReference="80"
      description="z of the velocity of endpoint a of the right thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable
      name="human[7].vb[1]"
      valueReference="81"
      description="x of the velocity of endpoint b of the right thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable
      name="human[7].vb[2]"
      valueReference="82"
      description="y of the velocity of endpoint b of the right thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable
      name="human[7].vb[3]"
      valueReference="83"
      description="z of the velocity of endpoint b of the right thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable
      name="human[8].a[1]"
      valueReference="84"
      description="x of endpoint a of the right calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable
      name="human[8].a[2]"
      valueReference="85"
      description="y of endpoint a of the right calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable
      name="human[8].a[3]"
      valueReference="86"
      description="z of endpoint a of the right calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable
      name="human[8].b[1]"
      valueReference="87"
      description="x of endpoint b of the right calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable
      name="human[8].b[2]"
      valueReference="88"
      description="y of endpoint b of the right calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable
      name="human[8].b[3]"
      valueReference="89"
      description="z of endpoint b of the right calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable
      name="human[8].va[1]"
      valueReference="90"
      description="x of the velocity of endpoint a of the right calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable
      name="human[8].va[2]"
      valueReference="91"
      description="y of the velocity of endpoint a of the right calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable
      name="human[8].va[3]"
      valueReference="92"
      description="z of the velocity of endpoint a of the right calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable
      name="human[8].vb[1]"
      valueReference="93"
      description="x of the velocity of endpoint b of the right calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable
      name="human[8].vb[2]"
      valueReference="94"
      description="y of the velocity of endpoint b of the right calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable
      name="human[8].vb[3]"
      valueReference="95"
      description="z of the velocity of endpoint b of the right calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable
      name="human[9].a[1]"
      valueReference="96"
      description="x of endpoint a of the left thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable
      name="human[9].a[2]"
      valueReference="97"
      description="y of endpoint a of the left thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable
      name="human[9].a[3]"
      valueReference="98"
      description="z of endpoint a of the left thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable
      name="human[9].b[1]"
      valueReference="99"
      description="x of endpoint b of the left thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable
      name="human[9].b[2]"
      valueReference="100"
      description="y of endpoint b of the left thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable
      name="human[9].b[3]"
      valueReference="101"
      description="z of endpoint b of the left thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable
      name="human[9].va[1]"
      valueReference="102"
      description="x of the velocity of endpoint a of the left thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable
      name="human[9].va[2]"
      valueReference="103"
      description="y of the velocity of endpoint a of the left thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable
      name="human[9].va[3]"
      valueReference="104"
      description="z of the velocity of endpoint a of the left thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable
      name="human[9].vb[1]"
      valueReference="105"
      description="x of the velocity of endpoint b of the left thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable
      name="human[9].vb[2]"
      valueReference="106"
      description="y of the velocity of endpoint b of the left thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable
      name="human[9].vb[3]"
      valueReference="107"
      description="z of the velocity of endpoint b of the left thigh capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable
      name="human[10].a[1]"
      valueReference="108"
      description="x of endpoint a of the left calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable
      name="human[10].a[2]"
      valueReference="109"
      description="y of endpoint a of the left calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable
      name="human[10].a[3]"
      valueReference="110"
      description="z of endpoint a of the left calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable
      name="human[10].b[1]"
      valueReference="111"
      description="x of endpoint b of the left calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable
      name="human[10].b[2]"
      valueReference="112"
      description="y of endpoint b of the left calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable
      name="human[10].b[3]"
      valueReference="113"
      description="z of endpoint b of the left calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable
      name="human[10].va[1]"
      valueReference="114"
      description="x of the velocity of endpoint a of the left calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable
      name="human[10].va[2]"
      valueReference="115"
      description="y of the velocity of endpoint a of the left calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable
      name="human[10].va[3]"
      valueReference="116"
      description="z of the velocity of endpoint a of the left calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable
      name="human[10].vb[1]"
      valueReference="117"
      description="x of the velocity of endpoint b of the left calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable
      name="human[10].vb[2]"
      valueReference="118"
      description="y of the velocity of endpoint b of the left calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable
      name="human[10].vb[3]"
      valueReference="119"
      description="z of the velocity of endpoint b of the left calf capsule axis (world frame)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable
      name="scenario"
      valueReference="0"
      description="scripted motion: 1 ellipse, 2 approach, 3 random_goals, 4 replay"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Enumeration declaredType="Scenario" min="1" max="4" start="1"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable
      name="seed"
      valueReference="1"
      description="seed of scenario 3 (random_goals)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable
      name="replay_file"
      valueReference="0"
      description="CSV file replayed by scenario 4 (replay): header time,x,y,yaw[,arm_reach]; world coordinates"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable
      name="center_x"
      valueReference="120"
      description="x of the centre of the scripted motion"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable
      name="center_y"
      valueReference="121"
      description="y of the centre of the scripted motion"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable
      name="radius"
      valueReference="122"
      description="size of the ellipse scenario: semi-axes (2 radius, radius)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m" min="0.0" max="1000.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable
      name="speed"
      valueReference="123"
      description="peak walking speed of scenario 3 (random_goals)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="m/s" min="0.0" max="15.0" start="1.6"/>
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
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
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
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
