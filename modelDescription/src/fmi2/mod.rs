//! FMI 2.0: the table seen as scalars (one per element, value references per base type), and
//! the description written from it.

mod description;
mod view;

pub use description::{dependency_indices, model_description_xml, write_description};
pub use view::{Fmi2Scalar, Fmi2View};
