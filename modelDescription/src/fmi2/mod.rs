//! FMI 2.0: the table seen as scalars (one per element, value references per base type), and
//! the description written from it.

mod description;
mod real_slots;
mod view;

pub use description::{dependency_indices, model_description_xml, write_description};
pub(crate) use real_slots::real_slots;
pub use real_slots::{RealSlot, Settable};
pub use view::{Fmi2Scalar, Fmi2View};
