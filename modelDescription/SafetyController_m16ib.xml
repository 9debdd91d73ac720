<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="SafetyController_m16ib"
  guid="{0962cc14-7cce-eab7-3e5a-e8c1d593bd90}"
  description="Safe set algorithm safety controller (Liu &amp; Tomizuka) for robot m16ib and human body10"
  generationTool="corobot_safety 0.1.0"
  author="corobot_safety contributors"
  version="0.1.0"
  copyright="Copyright the corobot_safety contributors"
  license="MIT OR Apache-2.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="SafetyController_m16ib"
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
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m4/s2">
      <BaseUnit m="4" s="-2"/>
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
  <TypeDefinitions>
    <SimpleType name="Status" description="what the safety controller did this step">
      <Enumeration>
        <Item name="pass_through" value="0" description="u = u_ref: the baseline control is safe"/>
        <Item name="modified" value="1" description="u is the minimally modified safe control"/>
        <Item name="relaxed" value="2" description="modified with a relaxed safety margin"/>
        <Item name="no_feasible" value="3" description="no feasible safe control: safe stop (braking)"/>
        <Item name="invalid_input" value="4" description="invalid input: safe stop (braking), no critical pair"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Criterion" description="when the safety controller modifies the control">
      <Enumeration>
        <Item name="reactive" value="1" description="while phi &gt;= 0, require phi&apos; &lt;= -eta"/>
        <Item name="forward_looking" value="2" description="when the baseline would reach phi(t + dt) &gt;= 0"/>
        <Item name="both" value="3" description="reactive and forward-looking together"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="VelocitySource" description="source of the human capsule endpoint velocities">
      <Enumeration>
        <Item name="measured" value="1" description="the va/vb inputs"/>
        <Item name="estimated" value="2" description="the online predictor, over its 1 - epsilon confidence set"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="IndexForm" description="form of the safety index phi">
      <Enumeration>
        <Item name="quadratic" value="1" description="phi = dmin^2 (1 + gamma) - d|d| - k_d d_dot"/>
        <Item name="normalized" value="2" description="eq. (7): phi = 1 + gamma - (d/dmin)^c - k1 d_dot/dmin"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Method" description="the safety method of the controller (structural: set before initialization)">
      <Enumeration>
        <Item name="ssa_paper" value="1" description="the safe set algorithm as published: the critical pair, phi&apos; &lt;= -eta, the input box"/>
        <Item name="ssa" value="2" description="this product&apos;s SSA: every pair, viability, no-approach rows, relaxation, brakes"/>
        <Item name="cbf" value="3" description="exponential control barrier function h&apos;&apos; + (a1 + a2) h&apos; + a1 a2 h &gt;= 0, h = d - dmin"/>
        <Item name="ssm" value="4" description="ISO/TS 15066 speed and separation monitoring: keep d &gt;= S_p"/>
        <Item name="pfm" value="5" description="potential field: u_ref plus k_rep (1/d - 1/d0) / d^2 away from each near pair"/>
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
      <Real unit="rad" start="1.5707963267948966"/>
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
      <Real unit="rad" start="-1.5707963267948966"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable
      name="q[6]"
      valueReference="5"
      description="measured position of joint 6"
      causality="input"
      variability="continuous">
      <Real unit="rad" start="3.141592653589793"/>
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
      description="baseline control of joint 1"
      causality="input"
      variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable
      name="u_ref[2]"
      valueReference="13"
      description="baseline control of joint 2"
      causality="input"
      variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable
      name="u_ref[3]"
      valueReference="14"
      description="baseline control of joint 3"
      causality="input"
      variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable
      name="u_ref[4]"
      valueReference="15"
      description="baseline control of joint 4"
      causality="input"
      variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable
      name="u_ref[5]"
      valueReference="16"
      description="baseline control of joint 5"
      causality="input"
      variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable
      name="u_ref[6]"
      valueReference="17"
      description="baseline control of joint 6"
      causality="input"
      variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable
      name="human[1].a[1]"
      valueReference="18"
      description="segment endpoint a of human capsule 1 (head), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable
      name="human[1].a[2]"
      valueReference="19"
      description="segment endpoint a of human capsule 1 (head), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable
      name="human[1].a[3]"
      valueReference="20"
      description="segment endpoint a of human capsule 1 (head), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable
      name="human[1].b[1]"
      valueReference="21"
      description="segment endpoint b of human capsule 1 (head), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable
      name="human[1].b[2]"
      valueReference="22"
      description="segment endpoint b of human capsule 1 (head), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable
      name="human[1].b[3]"
      valueReference="23"
      description="segment endpoint b of human capsule 1 (head), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable
      name="human[1].va[1]"
      valueReference="24"
      description="velocity of endpoint a of human capsule 1 (head), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable
      name="human[1].va[2]"
      valueReference="25"
      description="velocity of endpoint a of human capsule 1 (head), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable
      name="human[1].va[3]"
      valueReference="26"
      description="velocity of endpoint a of human capsule 1 (head), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable
      name="human[1].vb[1]"
      valueReference="27"
      description="velocity of endpoint b of human capsule 1 (head), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable
      name="human[1].vb[2]"
      valueReference="28"
      description="velocity of endpoint b of human capsule 1 (head), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable
      name="human[1].vb[3]"
      valueReference="29"
      description="velocity of endpoint b of human capsule 1 (head), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable
      name="human[2].a[1]"
      valueReference="30"
      description="segment endpoint a of human capsule 2 (trunk), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable
      name="human[2].a[2]"
      valueReference="31"
      description="segment endpoint a of human capsule 2 (trunk), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable
      name="human[2].a[3]"
      valueReference="32"
      description="segment endpoint a of human capsule 2 (trunk), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable
      name="human[2].b[1]"
      valueReference="33"
      description="segment endpoint b of human capsule 2 (trunk), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable
      name="human[2].b[2]"
      valueReference="34"
      description="segment endpoint b of human capsule 2 (trunk), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable
      name="human[2].b[3]"
      valueReference="35"
      description="segment endpoint b of human capsule 2 (trunk), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable
      name="human[2].va[1]"
      valueReference="36"
      description="velocity of endpoint a of human capsule 2 (trunk), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable
      name="human[2].va[2]"
      valueReference="37"
      description="velocity of endpoint a of human capsule 2 (trunk), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable
      name="human[2].va[3]"
      valueReference="38"
      description="velocity of endpoint a of human capsule 2 (trunk), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable
      name="human[2].vb[1]"
      valueReference="39"
      description="velocity of endpoint b of human capsule 2 (trunk), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable
      name="human[2].vb[2]"
      valueReference="40"
      description="velocity of endpoint b of human capsule 2 (trunk), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable
      name="human[2].vb[3]"
      valueReference="41"
      description="velocity of endpoint b of human capsule 2 (trunk), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable
      name="human[3].a[1]"
      valueReference="42"
      description="segment endpoint a of human capsule 3 (right upper arm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable
      name="human[3].a[2]"
      valueReference="43"
      description="segment endpoint a of human capsule 3 (right upper arm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable
      name="human[3].a[3]"
      valueReference="44"
      description="segment endpoint a of human capsule 3 (right upper arm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable
      name="human[3].b[1]"
      valueReference="45"
      description="segment endpoint b of human capsule 3 (right upper arm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable
      name="human[3].b[2]"
      valueReference="46"
      description="segment endpoint b of human capsule 3 (right upper arm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable
      name="human[3].b[3]"
      valueReference="47"
      description="segment endpoint b of human capsule 3 (right upper arm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable
      name="human[3].va[1]"
      valueReference="48"
      description="velocity of endpoint a of human capsule 3 (right upper arm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable
      name="human[3].va[2]"
      valueReference="49"
      description="velocity of endpoint a of human capsule 3 (right upper arm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable
      name="human[3].va[3]"
      valueReference="50"
      description="velocity of endpoint a of human capsule 3 (right upper arm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable
      name="human[3].vb[1]"
      valueReference="51"
      description="velocity of endpoint b of human capsule 3 (right upper arm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable
      name="human[3].vb[2]"
      valueReference="52"
      description="velocity of endpoint b of human capsule 3 (right upper arm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable
      name="human[3].vb[3]"
      valueReference="53"
      description="velocity of endpoint b of human capsule 3 (right upper arm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable
      name="human[4].a[1]"
      valueReference="54"
      description="segment endpoint a of human capsule 4 (right forearm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable
      name="human[4].a[2]"
      valueReference="55"
      description="segment endpoint a of human capsule 4 (right forearm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable
      name="human[4].a[3]"
      valueReference="56"
      description="segment endpoint a of human capsule 4 (right forearm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable
      name="human[4].b[1]"
      valueReference="57"
      description="segment endpoint b of human capsule 4 (right forearm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable
      name="human[4].b[2]"
      valueReference="58"
      description="segment endpoint b of human capsule 4 (right forearm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable
      name="human[4].b[3]"
      valueReference="59"
      description="segment endpoint b of human capsule 4 (right forearm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable
      name="human[4].va[1]"
      valueReference="60"
      description="velocity of endpoint a of human capsule 4 (right forearm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable
      name="human[4].va[2]"
      valueReference="61"
      description="velocity of endpoint a of human capsule 4 (right forearm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable
      name="human[4].va[3]"
      valueReference="62"
      description="velocity of endpoint a of human capsule 4 (right forearm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable
      name="human[4].vb[1]"
      valueReference="63"
      description="velocity of endpoint b of human capsule 4 (right forearm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable
      name="human[4].vb[2]"
      valueReference="64"
      description="velocity of endpoint b of human capsule 4 (right forearm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable
      name="human[4].vb[3]"
      valueReference="65"
      description="velocity of endpoint b of human capsule 4 (right forearm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable
      name="human[5].a[1]"
      valueReference="66"
      description="segment endpoint a of human capsule 5 (left upper arm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable
      name="human[5].a[2]"
      valueReference="67"
      description="segment endpoint a of human capsule 5 (left upper arm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable
      name="human[5].a[3]"
      valueReference="68"
      description="segment endpoint a of human capsule 5 (left upper arm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable
      name="human[5].b[1]"
      valueReference="69"
      description="segment endpoint b of human capsule 5 (left upper arm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable
      name="human[5].b[2]"
      valueReference="70"
      description="segment endpoint b of human capsule 5 (left upper arm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable
      name="human[5].b[3]"
      valueReference="71"
      description="segment endpoint b of human capsule 5 (left upper arm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable
      name="human[5].va[1]"
      valueReference="72"
      description="velocity of endpoint a of human capsule 5 (left upper arm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable
      name="human[5].va[2]"
      valueReference="73"
      description="velocity of endpoint a of human capsule 5 (left upper arm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable
      name="human[5].va[3]"
      valueReference="74"
      description="velocity of endpoint a of human capsule 5 (left upper arm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable
      name="human[5].vb[1]"
      valueReference="75"
      description="velocity of endpoint b of human capsule 5 (left upper arm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable
      name="human[5].vb[2]"
      valueReference="76"
      description="velocity of endpoint b of human capsule 5 (left upper arm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable
      name="human[5].vb[3]"
      valueReference="77"
      description="velocity of endpoint b of human capsule 5 (left upper arm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable
      name="human[6].a[1]"
      valueReference="78"
      description="segment endpoint a of human capsule 6 (left forearm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable
      name="human[6].a[2]"
      valueReference="79"
      description="segment endpoint a of human capsule 6 (left forearm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable
      name="human[6].a[3]"
      valueReference="80"
      description="segment endpoint a of human capsule 6 (left forearm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable
      name="human[6].b[1]"
      valueReference="81"
      description="segment endpoint b of human capsule 6 (left forearm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable
      name="human[6].b[2]"
      valueReference="82"
      description="segment endpoint b of human capsule 6 (left forearm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable
      name="human[6].b[3]"
      valueReference="83"
      description="segment endpoint b of human capsule 6 (left forearm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable
      name="human[6].va[1]"
      valueReference="84"
      description="velocity of endpoint a of human capsule 6 (left forearm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable
      name="human[6].va[2]"
      valueReference="85"
      description="velocity of endpoint a of human capsule 6 (left forearm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable
      name="human[6].va[3]"
      valueReference="86"
      description="velocity of endpoint a of human capsule 6 (left forearm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable
      name="human[6].vb[1]"
      valueReference="87"
      description="velocity of endpoint b of human capsule 6 (left forearm), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable
      name="human[6].vb[2]"
      valueReference="88"
      description="velocity of endpoint b of human capsule 6 (left forearm), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable
      name="human[6].vb[3]"
      valueReference="89"
      description="velocity of endpoint b of human capsule 6 (left forearm), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable
      name="human[7].a[1]"
      valueReference="90"
      description="segment endpoint a of human capsule 7 (right thigh), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable
      name="human[7].a[2]"
      valueReference="91"
      description="segment endpoint a of human capsule 7 (right thigh), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable
      name="human[7].a[3]"
      valueReference="92"
      description="segment endpoint a of human capsule 7 (right thigh), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable
      name="human[7].b[1]"
      valueReference="93"
      description="segment endpoint b of human capsule 7 (right thigh), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable
      name="human[7].b[2]"
      valueReference="94"
      description="segment endpoint b of human capsule 7 (right thigh), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable
      name="human[7].b[3]"
      valueReference="95"
      description="segment endpoint b of human capsule 7 (right thigh), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable
      name="human[7].va[1]"
      valueReference="96"
      description="velocity of endpoint a of human capsule 7 (right thigh), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable
      name="human[7].va[2]"
      valueReference="97"
      description="velocity of endpoint a of human capsule 7 (right thigh), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable
      name="human[7].va[3]"
      valueReference="98"
      description="velocity of endpoint a of human capsule 7 (right thigh), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable
      name="human[7].vb[1]"
      valueReference="99"
      description="velocity of endpoint b of human capsule 7 (right thigh), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable
      name="human[7].vb[2]"
      valueReference="100"
      description="velocity of endpoint b of human capsule 7 (right thigh), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable
      name="human[7].vb[3]"
      valueReference="101"
      description="velocity of endpoint b of human capsule 7 (right thigh), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable
      name="human[8].a[1]"
      valueReference="102"
      description="segment endpoint a of human capsule 8 (right calf), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable
      name="human[8].a[2]"
      valueReference="103"
      description="segment endpoint a of human capsule 8 (right calf), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable
      name="human[8].a[3]"
      valueReference="104"
      description="segment endpoint a of human capsule 8 (right calf), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable
      name="human[8].b[1]"
      valueReference="105"
      description="segment endpoint b of human capsule 8 (right calf), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable
      name="human[8].b[2]"
      valueReference="106"
      description="segment endpoint b of human capsule 8 (right calf), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable
      name="human[8].b[3]"
      valueReference="107"
      description="segment endpoint b of human capsule 8 (right calf), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable
      name="human[8].va[1]"
      valueReference="108"
      description="velocity of endpoint a of human capsule 8 (right calf), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable
      name="human[8].va[2]"
      valueReference="109"
      description="velocity of endpoint a of human capsule 8 (right calf), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable
      name="human[8].va[3]"
      valueReference="110"
      description="velocity of endpoint a of human capsule 8 (right calf), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable
      name="human[8].vb[1]"
      valueReference="111"
      description="velocity of endpoint b of human capsule 8 (right calf), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable
      name="human[8].vb[2]"
      valueReference="112"
      description="velocity of endpoint b of human capsule 8 (right calf), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable
      name="human[8].vb[3]"
      valueReference="113"
      description="velocity of endpoint b of human capsule 8 (right calf), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable
      name="human[9].a[1]"
      valueReference="114"
      description="segment endpoint a of human capsule 9 (left thigh), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable
      name="human[9].a[2]"
      valueReference="115"
      description="segment endpoint a of human capsule 9 (left thigh), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable
      name="human[9].a[3]"
      valueReference="116"
      description="segment endpoint a of human capsule 9 (left thigh), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable
      name="human[9].b[1]"
      valueReference="117"
      description="segment endpoint b of human capsule 9 (left thigh), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable
      name="human[9].b[2]"
      valueReference="118"
      description="segment endpoint b of human capsule 9 (left thigh), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable
      name="human[9].b[3]"
      valueReference="119"
      description="segment endpoint b of human capsule 9 (left thigh), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable
      name="human[9].va[1]"
      valueReference="120"
      description="velocity of endpoint a of human capsule 9 (left thigh), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable
      name="human[9].va[2]"
      valueReference="121"
      description="velocity of endpoint a of human capsule 9 (left thigh), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable
      name="human[9].va[3]"
      valueReference="122"
      description="velocity of endpoint a of human capsule 9 (left thigh), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable
      name="human[9].vb[1]"
      valueReference="123"
      description="velocity of endpoint b of human capsule 9 (left thigh), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable
      name="human[9].vb[2]"
      valueReference="124"
      description="velocity of endpoint b of human capsule 9 (left thigh), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable
      name="human[9].vb[3]"
      valueReference="125"
      description="velocity of endpoint b of human capsule 9 (left thigh), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable
      name="human[10].a[1]"
      valueReference="126"
      description="segment endpoint a of human capsule 10 (left calf), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable
      name="human[10].a[2]"
      valueReference="127"
      description="segment endpoint a of human capsule 10 (left calf), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable
      name="human[10].a[3]"
      valueReference="128"
      description="segment endpoint a of human capsule 10 (left calf), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable
      name="human[10].b[1]"
      valueReference="129"
      description="segment endpoint b of human capsule 10 (left calf), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable
      name="human[10].b[2]"
      valueReference="130"
      description="segment endpoint b of human capsule 10 (left calf), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable
      name="human[10].b[3]"
      valueReference="131"
      description="segment endpoint b of human capsule 10 (left calf), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable
      name="human[10].va[1]"
      valueReference="132"
      description="velocity of endpoint a of human capsule 10 (left calf), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable
      name="human[10].va[2]"
      valueReference="133"
      description="velocity of endpoint a of human capsule 10 (left calf), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable
      name="human[10].va[3]"
      valueReference="134"
      description="velocity of endpoint a of human capsule 10 (left calf), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable
      name="human[10].vb[1]"
      valueReference="135"
      description="velocity of endpoint b of human capsule 10 (left calf), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable
      name="human[10].vb[2]"
      valueReference="136"
      description="velocity of endpoint b of human capsule 10 (left calf), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable
      name="human[10].vb[3]"
      valueReference="137"
      description="velocity of endpoint b of human capsule 10 (left calf), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable
      name="u[1]"
      valueReference="138"
      description="safe control of joint 1"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable
      name="u[2]"
      valueReference="139"
      description="safe control of joint 2"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable
      name="u[3]"
      valueReference="140"
      description="safe control of joint 3"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable
      name="u[4]"
      valueReference="141"
      description="safe control of joint 4"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable
      name="u[5]"
      valueReference="142"
      description="safe control of joint 5"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable
      name="u[6]"
      valueReference="143"
      description="safe control of joint 6"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable
      name="phi"
      valueReference="144"
      description="safety index of the critical pair"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable
      name="d"
      valueReference="145"
      description="surface distance of the critical pair (negative: overlap)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable
      name="d_dot"
      valueReference="146"
      description="rate of the critical distance"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 148 -->
    <ScalarVariable
      name="active"
      valueReference="0"
      description="true when u differs from u_ref"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 149 -->
    <ScalarVariable
      name="critical_robot"
      valueReference="0"
      description="robot capsule of the critical pair (1-based); 0: no pair (status 4 invalid_input)"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Integer min="0" max="6"/>
    </ScalarVariable>
    <!-- index 150 -->
    <ScalarVariable
      name="critical_human"
      valueReference="1"
      description="human capsule of the critical pair (1-based); 0: no pair (status 4 invalid_input)"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Integer min="0" max="10"/>
    </ScalarVariable>
    <!-- index 151 -->
    <ScalarVariable
      name="status"
      valueReference="2"
      description="what the controller did: 0 pass_through, 1 modified, 2 relaxed, 3 no_feasible, 4 invalid_input"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Enumeration declaredType="Status" min="0" max="4"/>
    </ScalarVariable>
    <!-- index 152 -->
    <ScalarVariable
      name="dmin"
      valueReference="147"
      description="uniform minimum distance: floor of every human[i].dmin"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 153 -->
    <ScalarVariable
      name="gamma"
      valueReference="148"
      description="margin of the safe set, D = dmin^2 (1 + gamma)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1" start="0.1"/>
    </ScalarVariable>
    <!-- index 154 -->
    <ScalarVariable
      name="k_d"
      valueReference="149"
      description="weight of d_dot in phi = D - d^2 - k_d d_dot"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="s" start="1.0"/>
    </ScalarVariable>
    <!-- index 155 -->
    <ScalarVariable
      name="c"
      valueReference="150"
      description="exponent c of the general safety index (index_form 2)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1" start="2.0"/>
    </ScalarVariable>
    <!-- index 156 -->
    <ScalarVariable
      name="k1"
      valueReference="151"
      description="gain k1 of the general safety index (index_form 2)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="s" start="1.0"/>
    </ScalarVariable>
    <!-- index 157 -->
    <ScalarVariable
      name="eta"
      valueReference="152"
      description="margin of the set of safe control, phi&apos; &lt;= -eta"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1/s" start="0.01"/>
    </ScalarVariable>
    <!-- index 158 -->
    <ScalarVariable
      name="dt"
      valueReference="153"
      description="controller sample time"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="s" start="0.05"/>
    </ScalarVariable>
    <!-- index 159 -->
    <ScalarVariable
      name="epsilon"
      valueReference="154"
      description="probability left outside the predictor&apos;s confidence set"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 160 -->
    <ScalarVariable
      name="horizon"
      valueReference="155"
      description="look-ahead of the forward-looking criterion, at least dt; 0: the time the slowest joint needs to stop from its enforced speed limit at its input bound alone"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- index 161 -->
    <ScalarVariable
      name="human[1].radius"
      valueReference="156"
      description="radius of human capsule 1 (head)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.3"/>
    </ScalarVariable>
    <!-- index 162 -->
    <ScalarVariable
      name="human[1].dmin"
      valueReference="157"
      description="minimum distance to human capsule 1 (head), eq. (6)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 163 -->
    <ScalarVariable
      name="human[2].radius"
      valueReference="158"
      description="radius of human capsule 2 (trunk)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.22"/>
    </ScalarVariable>
    <!-- index 164 -->
    <ScalarVariable
      name="human[2].dmin"
      valueReference="159"
      description="minimum distance to human capsule 2 (trunk), eq. (6)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 165 -->
    <ScalarVariable
      name="human[3].radius"
      valueReference="160"
      description="radius of human capsule 3 (right upper arm)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.07"/>
    </ScalarVariable>
    <!-- index 166 -->
    <ScalarVariable
      name="human[3].dmin"
      valueReference="161"
      description="minimum distance to human capsule 3 (right upper arm), eq. (6)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 167 -->
    <ScalarVariable
      name="human[4].radius"
      valueReference="162"
      description="radius of human capsule 4 (right forearm)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.07"/>
    </ScalarVariable>
    <!-- index 168 -->
    <ScalarVariable
      name="human[4].dmin"
      valueReference="163"
      description="minimum distance to human capsule 4 (right forearm), eq. (6)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 169 -->
    <ScalarVariable
      name="human[5].radius"
      valueReference="164"
      description="radius of human capsule 5 (left upper arm)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.07"/>
    </ScalarVariable>
    <!-- index 170 -->
    <ScalarVariable
      name="human[5].dmin"
      valueReference="165"
      description="minimum distance to human capsule 5 (left upper arm), eq. (6)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 171 -->
    <ScalarVariable
      name="human[6].radius"
      valueReference="166"
      description="radius of human capsule 6 (left forearm)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.07"/>
    </ScalarVariable>
    <!-- index 172 -->
    <ScalarVariable
      name="human[6].dmin"
      valueReference="167"
      description="minimum distance to human capsule 6 (left forearm), eq. (6)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 173 -->
    <ScalarVariable
      name="human[7].radius"
      valueReference="168"
      description="radius of human capsule 7 (right thigh)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.1"/>
    </ScalarVariable>
    <!-- index 174 -->
    <ScalarVariable
      name="human[7].dmin"
      valueReference="169"
      description="minimum distance to human capsule 7 (right thigh), eq. (6)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 175 -->
    <ScalarVariable
      name="human[8].radius"
      valueReference="170"
      description="radius of human capsule 8 (right calf)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.08"/>
    </ScalarVariable>
    <!-- index 176 -->
    <ScalarVariable
      name="human[8].dmin"
      valueReference="171"
      description="minimum distance to human capsule 8 (right calf), eq. (6)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 177 -->
    <ScalarVariable
      name="human[9].radius"
      valueReference="172"
      description="radius of human capsule 9 (left thigh)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.1"/>
    </ScalarVariable>
    <!-- index 178 -->
    <ScalarVariable
      name="human[9].dmin"
      valueReference="173"
      description="minimum distance to human capsule 9 (left thigh), eq. (6)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 179 -->
    <ScalarVariable
      name="human[10].radius"
      valueReference="174"
      description="radius of human capsule 10 (left calf)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.08"/>
    </ScalarVariable>
    <!-- index 180 -->
    <ScalarVariable
      name="human[10].dmin"
      valueReference="175"
      description="minimum distance to human capsule 10 (left calf), eq. (6)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 181 -->
    <ScalarVariable
      name="no_approach"
      valueReference="1"
      description="below its minimum distance, a pair may not get closer by the robot&apos;s own motion"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 182 -->
    <ScalarVariable
      name="u_max[1]"
      valueReference="176"
      description="input bound of joint 1"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s2" start="10.0"/>
    </ScalarVariable>
    <!-- index 183 -->
    <ScalarVariable
      name="u_max[2]"
      valueReference="177"
      description="input bound of joint 2"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s2" start="10.0"/>
    </ScalarVariable>
    <!-- index 184 -->
    <ScalarVariable
      name="u_max[3]"
      valueReference="178"
      description="input bound of joint 3"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s2" start="10.0"/>
    </ScalarVariable>
    <!-- index 185 -->
    <ScalarVariable
      name="u_max[4]"
      valueReference="179"
      description="input bound of joint 4"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s2" start="10.0"/>
    </ScalarVariable>
    <!-- index 186 -->
    <ScalarVariable
      name="u_max[5]"
      valueReference="180"
      description="input bound of joint 5"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s2" start="10.0"/>
    </ScalarVariable>
    <!-- index 187 -->
    <ScalarVariable
      name="u_max[6]"
      valueReference="181"
      description="input bound of joint 6"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s2" start="10.0"/>
    </ScalarVariable>
    <!-- index 188 -->
    <ScalarVariable
      name="q_min[1]"
      valueReference="182"
      description="lower position limit of joint 1"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="-3.141592653589793"/>
    </ScalarVariable>
    <!-- index 189 -->
    <ScalarVariable
      name="q_min[2]"
      valueReference="183"
      description="lower position limit of joint 2"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 190 -->
    <ScalarVariable
      name="q_min[3]"
      valueReference="184"
      description="lower position limit of joint 3"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="-3.141592653589793"/>
    </ScalarVariable>
    <!-- index 191 -->
    <ScalarVariable
      name="q_min[4]"
      valueReference="185"
      description="lower position limit of joint 4"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="-3.141592653589793"/>
    </ScalarVariable>
    <!-- index 192 -->
    <ScalarVariable
      name="q_min[5]"
      valueReference="186"
      description="lower position limit of joint 5"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="-1.5707963267948966"/>
    </ScalarVariable>
    <!-- index 193 -->
    <ScalarVariable
      name="q_min[6]"
      valueReference="187"
      description="lower position limit of joint 6"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="-3.141592653589793"/>
    </ScalarVariable>
    <!-- index 194 -->
    <ScalarVariable
      name="q_max[1]"
      valueReference="188"
      description="upper position limit of joint 1"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 195 -->
    <ScalarVariable
      name="q_max[2]"
      valueReference="189"
      description="upper position limit of joint 2"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 196 -->
    <ScalarVariable
      name="q_max[3]"
      valueReference="190"
      description="upper position limit of joint 3"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 197 -->
    <ScalarVariable
      name="q_max[4]"
      valueReference="191"
      description="upper position limit of joint 4"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 198 -->
    <ScalarVariable
      name="q_max[5]"
      valueReference="192"
      description="upper position limit of joint 5"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="1.5707963267948966"/>
    </ScalarVariable>
    <!-- index 199 -->
    <ScalarVariable
      name="q_max[6]"
      valueReference="193"
      description="upper position limit of joint 6"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 200 -->
    <ScalarVariable
      name="dq_max[1]"
      valueReference="194"
      description="speed limit of joint 1"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <!-- index 201 -->
    <ScalarVariable
      name="dq_max[2]"
      valueReference="195"
      description="speed limit of joint 2"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <!-- index 202 -->
    <ScalarVariable
      name="dq_max[3]"
      valueReference="196"
      description="speed limit of joint 3"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <!-- index 203 -->
    <ScalarVariable
      name="dq_max[4]"
      valueReference="197"
      description="speed limit of joint 4"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <!-- index 204 -->
    <ScalarVariable
      name="dq_max[5]"
      valueReference="198"
      description="speed limit of joint 5"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="0.5"/>
    </ScalarVariable>
    <!-- index 205 -->
    <ScalarVariable
      name="dq_max[6]"
      valueReference="199"
      description="speed limit of joint 6"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="0.5"/>
    </ScalarVariable>
    <!-- index 206 -->
    <ScalarVariable
      name="criterion"
      valueReference="3"
      description="when to modify the control: 1 reactive, 2 forward_looking, 3 both"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Enumeration declaredType="Criterion" min="1" max="3" start="2"/>
    </ScalarVariable>
    <!-- index 207 -->
    <ScalarVariable
      name="velocity_source"
      valueReference="4"
      description="where the human velocities come from: 1 measured, 2 estimated"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Enumeration declaredType="VelocitySource" min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 208 -->
    <ScalarVariable
      name="index_form"
      valueReference="5"
      description="form of the safety index: 1 quadratic, 2 normalized"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Enumeration declaredType="IndexForm" min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 209 -->
    <ScalarVariable
      name="communication_step"
      valueReference="200"
      description="communication step the importer will use (fmi2DoStep&apos;s step); the controller predicts over it from the first output on. 0: not known, dt until an fmi2DoStep reports another step"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- index 210 -->
    <ScalarVariable
      name="method"
      valueReference="6"
      description="safety method (structural, set before initialization): 1 ssa_paper, 2 ssa, 3 cbf, 4 ssm, 5 pfm"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Enumeration declaredType="Method" min="1" max="5" start="2"/>
    </ScalarVariable>
    <!-- index 211 -->
    <ScalarVariable
      name="cbf_a1"
      valueReference="201"
      description="cbf: pole a1 of h&apos;&apos; + (a1 + a2) h&apos; + a1 a2 h &gt;= 0"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1/s" start="2.0"/>
    </ScalarVariable>
    <!-- index 212 -->
    <ScalarVariable
      name="cbf_a2"
      valueReference="202"
      description="cbf: pole a2 of h&apos;&apos; + (a1 + a2) h&apos; + a1 a2 h &gt;= 0"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1/s" start="4.0"/>
    </ScalarVariable>
    <!-- index 213 -->
    <ScalarVariable
      name="v_h"
      valueReference="203"
      description="ssm: human speed v_h in S_p (ISO 13855: 1.6 m/s walking)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m/s" start="1.6"/>
    </ScalarVariable>
    <!-- index 214 -->
    <ScalarVariable
      name="T_r"
      valueReference="204"
      description="ssm: reaction time T_r of the system in S_p"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="s" start="0.1"/>
    </ScalarVariable>
    <!-- index 215 -->
    <ScalarVariable
      name="T_s"
      valueReference="205"
      description="ssm: stopping time T_s of the robot in S_p; 0: its braking time from its enforced speed limits at the deceleration it can guarantee"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- index 216 -->
    <ScalarVariable
      name="C"
      valueReference="206"
      description="ssm: intrusion distance C in S_p (0: the arms are tracked as capsules)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 217 -->
    <ScalarVariable
      name="Z_d"
      valueReference="207"
      description="ssm: position uncertainty Z_d of the human (sensing) in S_p"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.05"/>
    </ScalarVariable>
    <!-- index 218 -->
    <ScalarVariable
      name="Z_r"
      valueReference="208"
      description="ssm: position uncertainty Z_r of the robot in S_p"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.01"/>
    </ScalarVariable>
    <!-- index 219 -->
    <ScalarVariable
      name="k_rep"
      valueReference="209"
      description="pfm: gain k_rep of the repulsion k_rep (1/d - 1/d0) / d^2"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m4/s2" start="0.05"/>
    </ScalarVariable>
    <!-- index 220 -->
    <ScalarVariable
      name="d0"
      valueReference="210"
      description="pfm: reach d0 of the repulsion"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.6"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="139" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="140" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="141" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="142" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="143" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="144" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="145" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="146" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="147" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="148" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="149" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="150" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="151" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="139"/>
      <Unknown index="140"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="145"/>
      <Unknown index="146"/>
      <Unknown index="147"/>
      <Unknown index="148"/>
      <Unknown index="149"/>
      <Unknown index="150"/>
      <Unknown index="151"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
