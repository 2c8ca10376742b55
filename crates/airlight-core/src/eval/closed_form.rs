// under construction
use crate::eval::Estimate; use crate::frame::Frame; use crate::error::EvalError;
pub fn evaluate(f: &Frame) -> Result<Estimate, EvalError> { Ok(super::reference::evaluate(f)) }
