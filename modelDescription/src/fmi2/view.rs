//! The table as FMI 2.0 sees it: every element of every variable that exists in FMI 2.0 is a
//! `ScalarVariable`, named `q[1]` … `q[3]` for a per-joint variable, with a value reference
//! unique within its base type (the order of the table).

use crate::variable::{BaseType, Shape, Variable};

/// One FMI 2.0 `ScalarVariable`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fmi2Scalar {
    /// Structured, 1-based per joint: `q[1]`.
    pub name: String,
    pub description: String,
    pub value_reference: u32,
    pub base_type: BaseType,
    /// Position of its variable in the table.
    pub variable: usize,
    /// Its element of that variable (0 for a scalar).
    pub element: usize,
}

/// Every FMI 2.0 scalar, in `<ModelVariables>` order, with an O(1) lookup by value reference.
#[derive(Debug)]
pub struct Fmi2View {
    scalars: Vec<Fmi2Scalar>,
    /// Per base type: value reference -> position in `scalars`.
    by_reference: [Vec<usize>; 3],
}

fn base_index(base: BaseType) -> usize {
    match base {
        BaseType::Real => 0,
        BaseType::Integer => 1,
        BaseType::Boolean => 2,
    }
}

impl Fmi2View {
    pub(crate) fn of<M>(variables: &[Variable<M>]) -> Fmi2View {
        let mut scalars = Vec::new();
        let mut by_reference: [Vec<usize>; 3] = [Vec::new(), Vec::new(), Vec::new()];
        for (position, variable) in variables.iter().enumerate() {
            if !variable.in_fmi2() {
                continue;
            }
            let base_type = variable.base_type();
            for element in 0..variable.elements() {
                let references = &mut by_reference[base_index(base_type)];
                let value_reference = u32::try_from(references.len()).unwrap_or(u32::MAX);
                references.push(scalars.len());
                let description = match variable.shape {
                    Shape::Joints => format!("{}, joint {}", variable.description, element + 1),
                    _ => variable.description.to_owned(),
                };
                scalars.push(Fmi2Scalar {
                    name: variable.element_name(element),
                    description,
                    value_reference,
                    base_type,
                    variable: position,
                    element,
                });
            }
        }
        Fmi2View {
            scalars,
            by_reference,
        }
    }

    /// Every scalar, in `<ModelVariables>` order (the 1-based `ModelStructure` index of
    /// `scalars()[k]` is `k + 1`).
    pub fn scalars(&self) -> &[Fmi2Scalar] {
        &self.scalars
    }

    /// The scalar of base type `base` with value reference `vr`, if there is one.
    #[inline]
    pub fn lookup(&self, base: BaseType, vr: u32) -> Option<&Fmi2Scalar> {
        let positions = &self.by_reference[base_index(base)];
        let position = *positions.get(usize::try_from(vr).ok()?)?;
        self.scalars.get(position)
    }

    /// The scalar named `name` (`q[2]`) and its position.
    pub fn find(&self, name: &str) -> Option<(usize, &Fmi2Scalar)> {
        self.scalars
            .iter()
            .enumerate()
            .find(|(_, scalar)| scalar.name == name)
    }
}
