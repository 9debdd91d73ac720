<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="SafetyController_planar2"
  guid="{084b7d85-d4a5-fcec-7552-d10c48353459}"
  description="Safe set algorithm safety controller (Liu &amp; Tomizuka) for robot planar2 and human disk"
  generationTool="corobot_safety 0.1.0"
  author="corobot_safety contributors"
  version="0.1.0"
  copyright="Copyright the corobot_safety contributors"
  license="MIT OR Apache-2.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="SafetyController_planar2"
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
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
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
      <Real unit="rad" start="0.5"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable
      name="q[2]"
      valueReference="1"
      description="measured position of joint 2"
      causality="input"
      variability="continuous">
      <Real unit="rad" start="0.8"/>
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
      description="baseline control of joint 1"
      causality="input"
      variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable
      name="u_ref[2]"
      valueReference="5"
      description="baseline control of joint 2"
      causality="input"
      variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable
      name="human[1].a[1]"
      valueReference="6"
      description="segment endpoint a of human capsule 1 (disk), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable
      name="human[1].a[2]"
      valueReference="7"
      description="segment endpoint a of human capsule 1 (disk), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable
      name="human[1].a[3]"
      valueReference="8"
      description="segment endpoint a of human capsule 1 (disk), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable
      name="human[1].b[1]"
      valueReference="9"
      description="segment endpoint b of human capsule 1 (disk), world x"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable
      name="human[1].b[2]"
      valueReference="10"
      description="segment endpoint b of human capsule 1 (disk), world y"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable
      name="human[1].b[3]"
      valueReference="11"
      description="segment endpoint b of human capsule 1 (disk), world z"
      causality="input"
      variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable
      name="human[1].va[1]"
      valueReference="12"
      description="velocity of endpoint a of human capsule 1 (disk), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable
      name="human[1].va[2]"
      valueReference="13"
      description="velocity of endpoint a of human capsule 1 (disk), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable
      name="human[1].va[3]"
      valueReference="14"
      description="velocity of endpoint a of human capsule 1 (disk), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable
      name="human[1].vb[1]"
      valueReference="15"
      description="velocity of endpoint b of human capsule 1 (disk), world x"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable
      name="human[1].vb[2]"
      valueReference="16"
      description="velocity of endpoint b of human capsule 1 (disk), world y"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable
      name="human[1].vb[3]"
      valueReference="17"
      description="velocity of endpoint b of human capsule 1 (disk), world z"
      causality="input"
      variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable
      name="u[1]"
      valueReference="18"
      description="safe control of joint 1"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable
      name="u[2]"
      valueReference="19"
      description="safe control of joint 2"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable
      name="phi"
      valueReference="20"
      description="safety index of the critical pair"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable
      name="d"
      valueReference="21"
      description="surface distance of the critical pair (negative: overlap)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable
      name="d_dot"
      valueReference="22"
      description="rate of the critical distance"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable
      name="active"
      valueReference="0"
      description="true when u differs from u_ref"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable
      name="critical_robot"
      valueReference="0"
      description="robot capsule of the critical pair (1-based); 0: no pair (status 4 invalid_input)"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Integer min="0" max="2"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable
      name="critical_human"
      valueReference="1"
      description="human capsule of the critical pair (1-based); 0: no pair (status 4 invalid_input)"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Integer min="0" max="1"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable
      name="status"
      valueReference="2"
      description="what the controller did: 0 pass_through, 1 modified, 2 relaxed, 3 no_feasible, 4 invalid_input"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Enumeration declaredType="Status" min="0" max="4"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable
      name="dmin"
      valueReference="23"
      description="uniform minimum distance: floor of every human[i].dmin"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.05"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable
      name="gamma"
      valueReference="24"
      description="margin of the safe set, D = dmin^2 (1 + gamma)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1" start="0.1"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable
      name="k_d"
      valueReference="25"
      description="weight of d_dot in phi = D - d^2 - k_d d_dot"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="s" start="1.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable
      name="c"
      valueReference="26"
      description="exponent c of the general safety index (index_form 2)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1" start="2.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable
      name="k1"
      valueReference="27"
      description="gain k1 of the general safety index (index_form 2)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="s" start="1.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable
      name="eta"
      valueReference="28"
      description="margin of the set of safe control, phi&apos; &lt;= -eta"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1/s" start="0.01"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable
      name="dt"
      valueReference="29"
      description="controller sample time"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="s" start="0.05"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable
      name="epsilon"
      valueReference="30"
      description="probability left outside the predictor&apos;s confidence set"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable
      name="horizon"
      valueReference="31"
      description="look-ahead of the forward-looking criterion, at least dt; 0: the time the slowest joint needs to stop from its enforced speed limit at its input bound alone"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable
      name="human[1].radius"
      valueReference="32"
      description="radius of human capsule 1 (disk)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.05"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable
      name="human[1].dmin"
      valueReference="33"
      description="minimum distance to human capsule 1 (disk), eq. (6)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.05"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable
      name="no_approach"
      valueReference="1"
      description="below its minimum distance, a pair may not get closer by the robot&apos;s own motion"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable
      name="u_max[1]"
      valueReference="34"
      description="input bound of joint 1"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m" start="5.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable
      name="u_max[2]"
      valueReference="35"
      description="input bound of joint 2"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="N.m" start="2.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable
      name="q_min[1]"
      valueReference="36"
      description="lower position limit of joint 1"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="-3.141592653589793"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable
      name="q_min[2]"
      valueReference="37"
      description="lower position limit of joint 2"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="-3.141592653589793"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable
      name="q_max[1]"
      valueReference="38"
      description="upper position limit of joint 1"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable
      name="q_max[2]"
      valueReference="39"
      description="upper position limit of joint 2"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad" start="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable
      name="dq_max[1]"
      valueReference="40"
      description="speed limit of joint 1"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable
      name="dq_max[2]"
      valueReference="41"
      description="speed limit of joint 2"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable
      name="criterion"
      valueReference="3"
      description="when to modify the control: 1 reactive, 2 forward_looking, 3 both"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Enumeration declaredType="Criterion" min="1" max="3" start="3"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable
      name="velocity_source"
      valueReference="4"
      description="where the human velocities come from: 1 measured, 2 estimated"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Enumeration declaredType="VelocitySource" min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable
      name="index_form"
      valueReference="5"
      description="form of the safety index: 1 quadratic, 2 normalized"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Enumeration declaredType="IndexForm" min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable
      name="communication_step"
      valueReference="42"
      description="communication step the importer will use (fmi2DoStep&apos;s step); the controller predicts over it from the first output on. 0: not known, dt until an fmi2DoStep reports another step"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable
      name="method"
      valueReference="6"
      description="safety method (structural, set before initialization): 1 ssa_paper, 2 ssa, 3 cbf, 4 ssm, 5 pfm"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Enumeration declaredType="Method" min="1" max="5" start="2"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable
      name="cbf_a1"
      valueReference="43"
      description="cbf: pole a1 of h&apos;&apos; + (a1 + a2) h&apos; + a1 a2 h &gt;= 0"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1/s" start="2.0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable
      name="cbf_a2"
      valueReference="44"
      description="cbf: pole a2 of h&apos;&apos; + (a1 + a2) h&apos; + a1 a2 h &gt;= 0"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="1/s" start="4.0"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable
      name="v_h"
      valueReference="45"
      description="ssm: human speed v_h in S_p (ISO 13855: 1.6 m/s walking)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m/s" start="1.6"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable
      name="T_r"
      valueReference="46"
      description="ssm: reaction time T_r of the system in S_p"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="s" start="0.1"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable
      name="T_s"
      valueReference="47"
      description="ssm: stopping time T_s of the robot in S_p; 0: its braking time from its enforced speed limits at the deceleration it can guarantee"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable
      name="C"
      valueReference="48"
      description="ssm: intrusion distance C in S_p (0: the arms are tracked as capsules)"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable
      name="Z_d"
      valueReference="49"
      description="ssm: position uncertainty Z_d of the human (sensing) in S_p"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.05"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable
      name="Z_r"
      valueReference="50"
      description="ssm: position uncertainty Z_r of the robot in S_p"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.01"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable
      name="k_rep"
      valueReference="51"
      description="pfm: gain k_rep of the repulsion k_rep (1/d - 1/d0) / d^2"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m4/s2" start="0.05"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable
      name="d0"
      valueReference="52"
      description="pfm: reach d0 of the repulsion"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real unit="m" start="0.6"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="19"/>
      <Unknown index="20"/>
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
