<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="SafetyController_m16ib"
  instantiationToken="{0962cc14-7cce-eab7-3e5a-e8c1d593bd90}"
  description="Safe set algorithm safety controller (Liu &amp; Tomizuka) for robot m16ib and human body10"
  generationTool="corobot_safety 0.1.0"
  author="corobot_safety contributors"
  version="0.1.0"
  copyright="Copyright the corobot_safety contributors"
  license="MIT OR Apache-2.0"
  variableNamingConvention="flat">
  <CoSimulation
    modelIdentifier="SafetyController_m16ib"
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
    hasEventMode="true"
    providesEvaluateDiscreteStates="false"/>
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
    <EnumerationType name="Status" description="what the safety controller did this step">
      <Item name="pass_through" value="0" description="u = u_ref: the baseline control is safe"/>
      <Item name="modified" value="1" description="u is the minimally modified safe control"/>
      <Item name="relaxed" value="2" description="modified with a relaxed safety margin"/>
      <Item name="no_feasible" value="3" description="no feasible safe control: safe stop (braking)"/>
      <Item name="invalid_input" value="4" description="invalid input: safe stop (braking), no critical pair"/>
    </EnumerationType>
    <EnumerationType name="Criterion" description="when the safety controller modifies the control">
      <Item name="reactive" value="1" description="while phi &gt;= 0, require phi&apos; &lt;= -eta"/>
      <Item name="forward_looking" value="2" description="when the baseline would reach phi(t + dt) &gt;= 0"/>
      <Item name="both" value="3" description="reactive and forward-looking together"/>
    </EnumerationType>
    <EnumerationType name="VelocitySource" description="source of the human capsule endpoint velocities">
      <Item name="measured" value="1" description="the va/vb inputs"/>
      <Item name="estimated" value="2" description="the online predictor, over its 1 - epsilon confidence set"/>
    </EnumerationType>
    <EnumerationType name="IndexForm" description="form of the safety index phi">
      <Item name="quadratic" value="1" description="phi = dmin^2 (1 + gamma) - d|d| - k_d d_dot"/>
      <Item name="normalized" value="2" description="eq. (7): phi = 1 + gamma - (d/dmin)^c - k1 d_dot/dmin"/>
    </EnumerationType>
    <EnumerationType name="Method" description="the safety method of the controller (structural: set before initialization)">
      <Item name="ssa_paper" value="1" description="the safe set algorithm as published: the critical pair, phi&apos; &lt;= -eta, the input box"/>
      <Item name="ssa" value="2" description="this product&apos;s SSA: every pair, viability, no-approach rows, relaxation, brakes"/>
      <Item name="cbf" value="3" description="exponential control barrier function h&apos;&apos; + (a1 + a2) h&apos; + a1 a2 h &gt;= 0, h = d - dmin"/>
      <Item name="ssm" value="4" description="ISO/TS 15066 speed and separation monitoring: keep d &gt;= S_p"/>
      <Item name="pfm" value="5" description="potential field: u_ref plus k_rep (1/d - 1/d0) / d^2 away from each near pair"/>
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
    <UInt64
      name="humans"
      valueReference="1"
      description="number of humans: sizes the capsule arrays [humans, capsules per human, ...]"
      causality="structuralParameter"
      variability="fixed"
      initial="exact"
      min="1"
      max="16"
      start="1"/>
    <Clock
      name="sample"
      valueReference="2"
      description="the controller&apos;s sample: periodic, interval dt"
      causality="input"
      variability="discrete"
      intervalVariability="fixed"/>
    <Float64
      name="q"
      valueReference="10"
      description="measured position of each joint"
      causality="input"
      variability="continuous"
      unit="rad"
      start="0.0 1.5707963267948966 0.0 0.0 -1.5707963267948966 3.141592653589793">
      <Dimension start="6"/>
    </Float64>
    <Float64
      name="dq"
      valueReference="11"
      description="measured speed of each joint"
      causality="input"
      variability="continuous"
      unit="rad/s"
      start="0.0 0.0 0.0 0.0 0.0 0.0">
      <Dimension start="6"/>
    </Float64>
    <Float64
      name="u_ref"
      valueReference="12"
      description="baseline control of each joint"
      causality="input"
      variability="continuous"
      unit="rad/s2"
      start="0.0 0.0 0.0 0.0 0.0 0.0">
      <Dimension start="6"/>
    </Float64>
    <Float64
      name="human_a"
      valueReference="13"
      description="segment endpoint a of each human capsule, world x, y, z"
      causality="input"
      variability="continuous"
      unit="m"
      start="0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0">
      <Dimension valueReference="1"/>
      <Dimension start="10"/>
      <Dimension start="3"/>
    </Float64>
    <Float64
      name="human_b"
      valueReference="14"
      description="segment endpoint b of each human capsule, world x, y, z"
      causality="input"
      variability="continuous"
      unit="m"
      start="0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0">
      <Dimension valueReference="1"/>
      <Dimension start="10"/>
      <Dimension start="3"/>
    </Float64>
    <Float64
      name="human_va"
      valueReference="15"
      description="velocity of endpoint a of each human capsule, world x, y, z"
      causality="input"
      variability="continuous"
      unit="m/s"
      start="0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0">
      <Dimension valueReference="1"/>
      <Dimension start="10"/>
      <Dimension start="3"/>
    </Float64>
    <Float64
      name="human_vb"
      valueReference="16"
      description="velocity of endpoint b of each human capsule, world x, y, z"
      causality="input"
      variability="continuous"
      unit="m/s"
      start="0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0">
      <Dimension valueReference="1"/>
      <Dimension start="10"/>
      <Dimension start="3"/>
    </Float64>
    <Float64
      name="u"
      valueReference="17"
      description="safe control of each joint"
      causality="output"
      variability="discrete"
      initial="calculated"
      clocks="2"
      unit="rad/s2">
      <Dimension start="6"/>
    </Float64>
    <Float64
      name="phi"
      valueReference="18"
      description="safety index of the critical pair"
      causality="output"
      variability="discrete"
      initial="calculated"
      clocks="2"
      unit="1"/>
    <Float64
      name="d"
      valueReference="19"
      description="surface distance of the critical pair (negative: overlap)"
      causality="output"
      variability="discrete"
      initial="calculated"
      clocks="2"
      unit="m"/>
    <Float64
      name="d_dot"
      valueReference="20"
      description="rate of the critical distance"
      causality="output"
      variability="discrete"
      initial="calculated"
      clocks="2"
      unit="m/s"/>
    <Boolean
      name="active"
      valueReference="21"
      description="true when u differs from u_ref"
      causality="output"
      variability="discrete"
      initial="calculated"
      clocks="2"/>
    <Int32
      name="critical_robot"
      valueReference="22"
      description="robot capsule of the critical pair (1-based); 0: no pair (status 4 invalid_input)"
      causality="output"
      variability="discrete"
      initial="calculated"
      clocks="2"
      min="0"
      max="6"/>
    <Int32
      name="critical_human"
      valueReference="23"
      description="human capsule of the critical pair (1-based); 0: no pair (status 4 invalid_input)"
      causality="output"
      variability="discrete"
      initial="calculated"
      clocks="2"
      min="0"
      max="10"/>
    <Enumeration
      name="status"
      valueReference="24"
      description="what the controller did: 0 pass_through, 1 modified, 2 relaxed, 3 no_feasible, 4 invalid_input"
      causality="output"
      variability="discrete"
      initial="calculated"
      clocks="2"
      declaredType="Status"
      min="0"
      max="4"/>
    <Float64
      name="dmin"
      valueReference="25"
      description="uniform minimum distance: floor of every human[i].dmin"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="m"
      start="0.2"/>
    <Float64
      name="gamma"
      valueReference="26"
      description="margin of the safe set, D = dmin^2 (1 + gamma)"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="1"
      start="0.1"/>
    <Float64
      name="k_d"
      valueReference="27"
      description="weight of d_dot in phi = D - d^2 - k_d d_dot"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="s"
      start="1.0"/>
    <Float64
      name="c"
      valueReference="28"
      description="exponent c of the general safety index (index_form 2)"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="1"
      start="2.0"/>
    <Float64
      name="k1"
      valueReference="29"
      description="gain k1 of the general safety index (index_form 2)"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="s"
      start="1.0"/>
    <Float64
      name="eta"
      valueReference="30"
      description="margin of the set of safe control, phi&apos; &lt;= -eta"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="1/s"
      start="0.01"/>
    <Float64
      name="dt"
      valueReference="31"
      description="controller sample time"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="s"
      start="0.05"/>
    <Float64
      name="epsilon"
      valueReference="32"
      description="probability left outside the predictor&apos;s confidence set"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="1"
      start="0.05"/>
    <Float64
      name="horizon"
      valueReference="33"
      description="look-ahead of the forward-looking criterion, at least dt; 0: the time the slowest joint needs to stop from its enforced speed limit at its input bound alone"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="s"
      start="0.0"/>
    <Float64
      name="human_radius"
      valueReference="34"
      description="radius of each human capsule"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="m"
      start="0.3 0.22 0.07 0.07 0.07 0.07 0.1 0.08 0.1 0.08">
      <Dimension valueReference="1"/>
      <Dimension start="10"/>
    </Float64>
    <Float64
      name="human_dmin"
      valueReference="35"
      description="minimum distance to each human capsule, eq. (6)"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="m"
      start="0.2 0.2 0.2 0.2 0.2 0.2 0.2 0.2 0.2 0.2">
      <Dimension valueReference="1"/>
      <Dimension start="10"/>
    </Float64>
    <Boolean
      name="no_approach"
      valueReference="36"
      description="below its minimum distance, a pair may not get closer by the robot&apos;s own motion"
      causality="parameter"
      variability="tunable"
      initial="exact"
      start="true"/>
    <Float64
      name="u_max"
      valueReference="37"
      description="input bound of each joint"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="rad/s2"
      start="10.0 10.0 10.0 10.0 10.0 10.0">
      <Dimension start="6"/>
    </Float64>
    <Float64
      name="q_min"
      valueReference="38"
      description="lower position limit of each joint"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="rad"
      start="-3.141592653589793 0.0 -3.141592653589793 -3.141592653589793 -1.5707963267948966 -3.141592653589793">
      <Dimension start="6"/>
    </Float64>
    <Float64
      name="q_max"
      valueReference="39"
      description="upper position limit of each joint"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="rad"
      start="3.141592653589793 3.141592653589793 3.141592653589793 3.141592653589793 1.5707963267948966 3.141592653589793">
      <Dimension start="6"/>
    </Float64>
    <Float64
      name="dq_max"
      valueReference="40"
      description="speed limit of each joint"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="rad/s"
      start="1.0 1.0 1.0 1.0 0.5 0.5">
      <Dimension start="6"/>
    </Float64>
    <Enumeration
      name="criterion"
      valueReference="41"
      description="when to modify the control: 1 reactive, 2 forward_looking, 3 both"
      causality="parameter"
      variability="tunable"
      initial="exact"
      declaredType="Criterion"
      min="1"
      max="3"
      start="2"/>
    <Enumeration
      name="velocity_source"
      valueReference="42"
      description="where the human velocities come from: 1 measured, 2 estimated"
      causality="parameter"
      variability="tunable"
      initial="exact"
      declaredType="VelocitySource"
      min="1"
      max="2"
      start="1"/>
    <Enumeration
      name="index_form"
      valueReference="43"
      description="form of the safety index: 1 quadratic, 2 normalized"
      causality="parameter"
      variability="tunable"
      initial="exact"
      declaredType="IndexForm"
      min="1"
      max="2"
      start="1"/>
    <Float64
      name="communication_step"
      valueReference="44"
      description="communication step the importer will use (fmi2DoStep&apos;s step); the controller predicts over it from the first output on. 0: not known, dt until an fmi2DoStep reports another step"
      causality="parameter"
      variability="fixed"
      initial="exact"
      unit="s"
      start="0.0"/>
    <Enumeration
      name="method"
      valueReference="45"
      description="safety method (structural, set before initialization): 1 ssa_paper, 2 ssa, 3 cbf, 4 ssm, 5 pfm"
      causality="parameter"
      variability="fixed"
      initial="exact"
      declaredType="Method"
      min="1"
      max="5"
      start="2"/>
    <Float64
      name="cbf_a1"
      valueReference="46"
      description="cbf: pole a1 of h&apos;&apos; + (a1 + a2) h&apos; + a1 a2 h &gt;= 0"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="1/s"
      start="2.0"/>
    <Float64
      name="cbf_a2"
      valueReference="47"
      description="cbf: pole a2 of h&apos;&apos; + (a1 + a2) h&apos; + a1 a2 h &gt;= 0"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="1/s"
      start="4.0"/>
    <Float64
      name="v_h"
      valueReference="48"
      description="ssm: human speed v_h in S_p (ISO 13855: 1.6 m/s walking)"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="m/s"
      start="1.6"/>
    <Float64
      name="T_r"
      valueReference="49"
      description="ssm: reaction time T_r of the system in S_p"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="s"
      start="0.1"/>
    <Float64
      name="T_s"
      valueReference="50"
      description="ssm: stopping time T_s of the robot in S_p; 0: its braking time from its enforced speed limits at the deceleration it can guarantee"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="s"
      start="0.0"/>
    <Float64
      name="C"
      valueReference="51"
      description="ssm: intrusion distance C in S_p (0: the arms are tracked as capsules)"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="m"
      start="0.0"/>
    <Float64
      name="Z_d"
      valueReference="52"
      description="ssm: position uncertainty Z_d of the human (sensing) in S_p"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="m"
      start="0.05"/>
    <Float64
      name="Z_r"
      valueReference="53"
      description="ssm: position uncertainty Z_r of the robot in S_p"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="m"
      start="0.01"/>
    <Float64
      name="k_rep"
      valueReference="54"
      description="pfm: gain k_rep of the repulsion k_rep (1/d - 1/d0) / d^2"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="m4/s2"
      start="0.05"/>
    <Float64
      name="d0"
      valueReference="55"
      description="pfm: reach d0 of the repulsion"
      causality="parameter"
      variability="tunable"
      initial="exact"
      unit="m"
      start="0.6"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="17" dependencies="10 11 12 13 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="18" dependencies="10 11 12 13 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="19" dependencies="10 11 12 13 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="20" dependencies="10 11 12 13 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="21" dependencies="10 11 12 13 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="22" dependencies="10 11 12 13 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="23" dependencies="10 11 12 13 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="24" dependencies="10 11 12 13 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
