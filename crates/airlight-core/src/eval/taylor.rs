// under construction
use crate::eval::{Estimate, Expansion}; use crate::frame::Frame; use crate::error::EvalError;
pub fn first(f: &Frame, _t: usize, _e: Expansion) -> Result<Estimate, EvalError> { Ok(super::reference::evaluate(f)) }
pub fn dual(f: &Frame, _t: usize, _e: Expansion) -> Result<Estimate, EvalError> { Ok(super::reference::evaluate(f)) }
