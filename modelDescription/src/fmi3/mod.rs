//! FMI 3.0: the table seen as array variables in one value-reference space (`time` first), the
//! description written from it, and the terminals of `terminalsAndIcons.xml`.

mod description;
mod terminals;
mod view;

pub use description::{model_description_xml, unit_of, write_description, TIME_DESCRIPTION};
pub use terminals::{
    terminals_and_icons_xml, write_terminals_and_icons, MATCHING_RULE, TERMINALS_AND_ICONS_PATH,
    VARIABLE_KIND,
};
pub use view::{Fmi3Reference, Fmi3View, TIME_VALUE_REFERENCE};
