//! FMI 3.0: the table seen as array variables in one value-reference space (`time` first), and
//! the description written from it.

mod description;
mod view;

pub use description::{model_description_xml, unit_of, write_description, TIME_DESCRIPTION};
pub use view::{Fmi3Reference, Fmi3View, TIME_VALUE_REFERENCE};
