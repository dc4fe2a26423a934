//! finepoint-msgs: the wire contract between the scheduler, the estimator
//! and the controller — `#[repr(C)]`, fixed-size, zero-copy message types.
//!
//! The message types arrive with the closed-loop issue; this crate exists
//! now so the layering (`runtime` → `components/*` → `msgs`) is fixed from
//! the start.
