//! The log categories both FMUs offer, and which of them an instance has switched on. Every
//! Error and Fatal is sent whatever the categories say; each runtime writes the message to its
//! standard's callback.

use model_description::LOG_CATEGORIES;

/// A log category (the names of `<LogCategories>`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Category {
    /// Calls that return Error or Fatal: always sent.
    StatusError,
    /// Calls that return Warning (or Discard).
    StatusWarning,
    /// Lifecycle: instantiation, initialization, modes, reset, termination, FMU states.
    Events,
    /// Every call.
    All,
}

impl Category {
    pub const ALL: [Category; 4] = [
        Category::StatusError,
        Category::StatusWarning,
        Category::Events,
        Category::All,
    ];

    /// The name in `<LogCategories>`.
    pub fn name(self) -> &'static str {
        LOG_CATEGORIES[self as usize].name
    }

    /// The category named `name`, if this FMU has one.
    pub fn from_name(name: &[u8]) -> Option<Category> {
        Category::ALL
            .into_iter()
            .find(|category| category.name().as_bytes() == name)
    }

    /// "unknown log category ...; the categories of this FMU are ...", for a refusal.
    pub fn unknown(name: &[u8]) -> String {
        let known: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
        format!(
            "unknown log category \"{}\"; the categories of this FMU are {}",
            String::from_utf8_lossy(name),
            known.join(", ")
        )
    }
}

/// Which categories are on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Enabled([bool; 4]);

impl Enabled {
    /// Every category on or off (loggingOn of Instantiate).
    pub fn all(on: bool) -> Self {
        Enabled([on; 4])
    }

    pub fn is_on(&self, category: Category) -> bool {
        self.0[category as usize]
    }

    /// SetDebugLogging: `chosen` is `None` for every category (nCategories = 0).
    pub fn set(&mut self, on: bool, chosen: Option<[bool; 4]>) {
        match chosen {
            None => self.0 = [on; 4],
            Some(chosen) => {
                for category in Category::ALL {
                    if chosen[category as usize] {
                        self.0[category as usize] = on;
                    }
                }
            }
        }
    }
}
