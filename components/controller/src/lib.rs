//! finepoint-controller: the model-predictive controller on clarabel and the
//! LQR baseline it is measured against (PHYSICS.md, "Controller").
//!
//! Empty for now: it arrives with the closed-loop issue.
