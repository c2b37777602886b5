//! What is specific to Favier's paper ("Spontaneous knotting of a flexible fiber in chaotic
//! flows"): the values he quotes, his statements with a verdict against this run's data, and
//! his Alexander-only classification beside ours. The rest of `report` is generic: a second
//! study would add a sibling of this module.

pub mod classification;
pub mod paper_values;
pub mod statements;
