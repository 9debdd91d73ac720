//! Safety index, criteria, safe-control constraints, the modification QP and the controller.

pub mod qp;
