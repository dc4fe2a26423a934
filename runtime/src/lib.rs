//! finepoint-runtime
