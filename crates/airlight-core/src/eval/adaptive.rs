// under construction
use crate::eval::Estimate; use crate::frame::Frame;
pub fn evaluate(f: &Frame, _tol: f64, _t: usize) -> Estimate { super::reference::evaluate(f) }
