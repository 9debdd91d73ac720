//! The "Methods" section of a SafetyController's page: each value of `method`, its equations,
//! its references and what it reports as `phi` and `status`.

use crate::models::enumerations::Coded;
use crate::safety::{Method, MethodSettings};

/// The section's HTML body.
pub(super) fn methods_section() -> String {
    let defaults = MethodSettings::default();
    let items: String = [
        Method::SsaPaper,
        Method::Ssa,
        Method::Cbf,
        Method::Ssm,
        Method::Pfm,
    ]
    .iter()
    .map(|&m| {
        format!(
            "<h3><code>method</code> = {} <code>{}</code></h3>\n{}\n",
            m.code(),
            m.item_name(),
            method_text(m, &defaults)
        )
    })
    .collect();
    format!(
        "<p>The structural parameter <code>method</code> (set before initialization) chooses \
         the safety method; every method reads the same inputs and writes the same outputs. \
         All methods other than <code>ssa</code> measure every robot/human capsule pair. \
         <code>d</code>, <code>d_dot</code>, <code>critical_robot</code> and \
         <code>critical_human</code> are those of the critical pair (smallest \
         <code>d / dmin</code>) for every method; <code>phi</code> is each method's own margin, \
         as stated below (positive: the method acts or the pair is unsafe). \
         <code>status</code> 0 is pass-through, 1 modified, 2 a requirement of the method given \
         up (even where <code>u</code> is <code>u_ref</code>), 3 braking, 4 invalid input \
         (braking).</p>\n{items}"
    )
}

/// The text of one method, with the default parameters.
fn method_text(method: Method, d: &MethodSettings) -> String {
    match method {
        Method::SsaPaper => SSA_PAPER.to_owned(),
        Method::Ssa => SSA.to_owned(),
        Method::Cbf => cbf_text(d),
        Method::Ssm => ssm_text(d),
        Method::Pfm => pfm_text(d),
    }
}

/// `ssa_paper`.
const SSA_PAPER: &str = "<p>The safe set algorithm as published (Liu and Tomizuka, \
    <em>Algorithmic Safety Measures for Intelligent Industrial Co-Robots</em>, ICRA 2016) and \
    as its authors' code computes it (SafeSetAlgorithm, <code>robotmove.m</code>): the \
    critical pair only, <code>phi = D - d^2 - k_d d'</code> with <code>D = dmin^2 (1 + \
    gamma)</code> (or the general form, <code>index_form</code>); criterion II asks \
    <code>phi(t + dt) = phi + dt phi' &lt;= -eta dt</code> (the case studies' \
    <code>U_S = {phi(k+1) &lt; 0}</code>) when <code>u_ref</code> would give \
    <code>phi(t + dt) &gt;= 0</code>; criterion I asks eq. 9, <code>phi' &lt;= -eta</code>, \
    while <code>phi &gt;= 0</code>. Eq. 10 is taken as the code takes it: <code>u_ref</code> \
    projected on each row it breaks, in turn, <code>u + W a (b - a u) / (a W a)</code> with \
    <code>W = M(q)</code> for torque input (the metric <code>Q = M(q)^-1</code>; the paper's \
    text says <code>Q = M(q)</code>, its code, which made its figures, projects with \
    <code>M</code>) and <code>W = I</code> for acceleration input, then every entry \
    clipped to the input box. Where the clip breaks a row, the row is given up (status 2); \
    the method never stops. No joint-limit viability, no-approach or braking rows. \
    <code>phi</code>: the critical pair's safety index. The reproduction baseline.</p>";

/// `ssa`.
const SSA: &str = "<p>This product's safe set algorithm: the rows of eq. 9 for every \
            pair that meets the criterion, the joints kept viable (they can always stop before \
            their limits), no pair below its <code>dmin</code> brought closer by the robot's \
            own motion (<code>no_approach</code>), a margin relaxed before the robot brakes \
            (status 2), then a safe stop (status 3). <code>phi</code>: the critical pair's \
            safety index.</p>";

/// `cbf`, with its default gains.
fn cbf_text(d: &MethodSettings) -> String {
    format!(
        "<p>An exponential control barrier function for every pair (Ames et al., \
             <em>Control Barrier Function Based Quadratic Programs for Safety Critical \
             Systems</em>, IEEE TAC 2017; relative degree two by Nguyen and Sreenath, \
             <em>Exponential Control Barrier Functions for Enforcing High Relative-Degree \
             Safety-Critical Constraints</em>, ACC 2016): <code>h = d - dmin</code>, each pair \
             keeps <code>h'' + (a1 + a2) h' + a1 a2 h &gt;= 0</code> with <code>a1</code> = \
             <code>cbf_a1</code> (default {a1} 1/s) and <code>a2</code> = <code>cbf_a2</code> \
             (default {a2} 1/s), <code>h''</code> affine in <code>u</code>; eq. 10's QP over \
             these rows with <code>ssa</code>'s input box, joint viability and brakes. Where the \
             rows cannot all be kept, the closest pair's row alone (status 2); else the safe \
             stop (status 3). <code>phi = -(h' + a1 h)</code>, the first-order barrier that the \
             condition keeps non-negative.</p>",
        a1 = d.cbf.a1,
        a2 = d.cbf.a2
    )
}

/// `ssm`, with its default parameters.
fn ssm_text(d: &MethodSettings) -> String {
    format!(
        "<p>Speed and separation monitoring (ISO/TS 15066:2016, 5.5.4): every pair keeps \
             the protective separation distance <code>S_p = v_h (T_r + T_s) + v_r T_r + S_s + C \
             + Z_d + Z_r</code>, <code>v_r</code> the robot's speed towards the human at the \
             pair (0 when moving away) and <code>S_s = v_r T_s / 2</code> its stopping distance \
             at constant deceleration within <code>T_s</code>. Defaults: <code>v_h</code> = \
             {v_h} m/s (ISO 13855, walking), <code>T_r</code> = {t_r} s (an assumed reaction of \
             sensing and control), <code>T_s</code> = 0: the robot's braking time from its \
             enforced speed limits at its guaranteed decelerations (this controller's own \
             characterisation), <code>C</code> = {c} m (the arms are tracked as capsules, so \
             nothing reaches beyond them; ISO 13855 gives 0.85 m where they are not), \
             <code>Z_d</code> = {z_d} m (sensing uncertainty of the human, assumed), \
             <code>Z_r</code> = {z_r} m (robot position uncertainty, assumed). The baseline is \
             followed where the separation allows it; each pair's speed towards the human after \
             the sample is capped at the largest one whose <code>S_p</code> the separation \
             keeps (status 1). Below <code>S_p</code> at standstill the robot brakes (a \
             category 2 stop) and may only move away (status 3). Where a cap cannot be met in \
             one sample, no pair's speed towards the human may grow (status 2). Joint viability \
             as <code>ssa</code>. <code>phi = S_p - d</code> at the critical pair.</p>",
        v_h = d.ssm.v_h,
        t_r = d.ssm.t_r,
        c = d.ssm.c,
        z_d = d.ssm.z_d,
        z_r = d.ssm.z_r
    )
}

/// `pfm`, with its default parameters.
fn pfm_text(d: &MethodSettings) -> String {
    format!(
        "<p>A repulsive potential field (Khatib, <em>Real-Time Obstacle Avoidance for \
             Manipulators and Mobile Robots</em>, IJRR 1986): for every pair closer than \
             <code>d0</code> (default {d0} m), the robot's closest point is pushed away from the \
             human at <code>k_rep (1/d - 1/d0) / d^2</code> (<code>k_rep</code> default {k_rep} \
             m4/s2; <code>d</code> taken as at least 1 mm), mapped to the joints by the \
             transposed Jacobian of that point (and <code>M(q)</code> for torque input), added \
             to <code>u_ref</code> and clipped to the input box (tightened by the joint limits \
             for acceleration input). No constraint and no stop: no guarantee. \
             <code>phi = d0 - d</code> at the critical pair.</p>",
        d0 = d.pfm.d0,
        k_rep = d.pfm.k_rep
    )
}
