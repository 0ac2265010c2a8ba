//! The packaged FMI 3.0 FMUs (`target/fmu/fmi3/*.fmu`) loaded with the `fmi` crate's FMI 3.0
//! importer (`fmi::fmi3`, feature "fmi3") as a master would: its instance drives the shipped
//! binary, against the pure model crate and the golden data.
//!
//! The crate (0.8, with fmi-schema 0.8.0) cannot read the shipped descriptions, which are valid
//! FMI 3.0; what it refuses and drops is pinned by the first two tests, and the others import a
//! copy of the shipped FMU whose description is respelled for it ([`import`]).
#![allow(clippy::expect_used)] // test helpers: a failed expectation is the test failure

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::InstanceCS;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use fmi::traits::FmiImport;
use model_description::Value;
use plant_model::{step, PlantInputs, Vec3};
use system_tests::golden::Golden;
use system_tests::packaged_fmi3::fmu_path_fmi3;

/// The fmi crate 0.8's FMI 3.0 schema (fmi-schema 0.8.0) refuses every attribute it does not
/// know (`strict(unknown_attribute)`), and does not know two that FMI 3.0 has and these
/// descriptions use:
///
/// - `<BaseUnit A="…">` and `K="…"`: `src/fmi3/unit.rs` reads the exponents of ampere and kelvin
///   from attributes named `a` and `k` (FMI 3.0 `fmi3Unit.xsd`: `A`, `K`);
/// - `unit` (and `quantity`, `displayUnit`, `relativeQuantity`, `unbounded`, `nominal`) of a
///   `<Float64>` variable: `src/fmi3/variable/mod.rs`, `impl_float_type!`, has none of them
///   (FMI 3.0 `fmi3Variable.xsd`: `RealVariableAttributes`).
///
/// So it refuses every FMI 3.0 description with a unit of current or a variable with a unit,
/// ours included ([`the_fmi_crate_0_8_refuses_the_units_of_fmi_3_0`] pins exactly that). The
/// other tests import a copy of the shipped FMU whose description spells the base-unit
/// attributes the crate's way and leaves the variables' `unit` out; the binary and every other
/// byte of the FMU are the shipped ones.
fn import(model_identifier: &str) -> Fmi3Import {
    let copy = respelled_copy(model_identifier, true, true);
    // The import unpacks the copy to a folder of its own: the copy is not needed afterwards.
    let import = fmi::import::from_path(&copy).expect("the fmi crate imports the FMI 3.0 FMU");
    let _ = std::fs::remove_file(&copy);
    import
}

/// A copy of the shipped FMU under target/robustness/fmi3 (a file of its own per call: tests run
/// in parallel) with the description respelled as asked.
fn respelled_copy(model_identifier: &str, base_units: bool, variable_units: bool) -> PathBuf {
    static CALLS: AtomicUsize = AtomicUsize::new(0);
    let shipped = fmu_path_fmi3(model_identifier).expect("packaged FMI 3.0 FMU");
    let copy = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!(
        "../target/robustness/fmi3/fmi-crate-0.8/{model_identifier}-{}-{}.fmu",
        std::process::id(),
        CALLS.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(copy.parent().expect("folder")).expect("scratch folder");
    let mut archive =
        zip::ZipArchive::new(std::fs::File::open(&shipped).expect("open")).expect("zip");
    let mut writer = zip::ZipWriter::new(std::fs::File::create(&copy).expect("create"));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).expect("entry");
        let name = entry.name().expect("entry name").into_owned();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).expect("read entry");
        if name == "modelDescription.xml" {
            let mut xml = String::from_utf8(bytes).expect("UTF-8");
            if base_units {
                xml = base_units_spelled_for_fmi_schema_0_8(&xml);
            }
            if variable_units {
                xml = without_variable_units(&xml);
            }
            bytes = xml.into_bytes();
        }
        writer.start_file(name, options).expect("start entry");
        writer.write_all(&bytes).expect("write entry");
    }
    writer.finish().expect("finish zip");
    copy
}

/// `A="…"` and `K="…"` of every `<BaseUnit …/>` as `a="…"` and `k="…"`; nothing else changed.
fn base_units_spelled_for_fmi_schema_0_8(xml: &str) -> String {
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(start) = rest.find("<BaseUnit") {
        let end = start + rest[start..].find('>').expect("closed BaseUnit");
        out.push_str(&rest[..start]);
        out.push_str(
            &rest[start..=end]
                .replace(" A=\"", " a=\"")
                .replace(" K=\"", " k=\""),
        );
        rest = &rest[end + 1..];
    }
    out.push_str(rest);
    out
}

/// Every ` unit="…"` attribute left out (only variables carry one in these descriptions).
fn without_variable_units(xml: &str) -> String {
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(i) = rest.find(" unit=\"") {
        out.push_str(&rest[..i]);
        let value = &rest[i + " unit=\"".len()..];
        rest = &value[value.find('"').expect("closed unit") + 1..];
    }
    out.push_str(rest);
    out
}

/// The error of importing `path` with the fmi crate, as text (`None` if it imports).
fn import_error(path: &Path) -> Option<String> {
    let error = fmi::import::from_path::<Fmi3Import>(path)
        .err()
        .map(|error| format!("{error:?}"));
    if path.starts_with(Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/robustness")) {
        let _ = std::fs::remove_file(path);
    }
    error
}

#[test]
fn the_fmi_crate_0_8_refuses_the_units_of_fmi_3_0() {
    // When this fails, the fmi crate reads FMI 3.0's units: import the shipped FMUs directly.
    for model_identifier in ["fmu_plant", "fmu_controller"] {
        let shipped = fmu_path_fmi3(model_identifier).expect("packaged FMI 3.0 FMU");
        let refused = import_error(&shipped).unwrap_or_default();
        assert!(
            refused.contains(r#"UnknownField { name: "BaseUnit", field: "A" }"#),
            "{model_identifier}, shipped: {refused:?}"
        );
        let refused =
            import_error(&respelled_copy(model_identifier, true, false)).unwrap_or_default();
        assert!(
            refused.contains(r#"UnknownField { name: "FmiFloat64", field: "unit" }"#),
            "{model_identifier}, base units respelled: {refused:?}"
        );
        assert_eq!(
            import_error(&respelled_copy(model_identifier, true, true)),
            None,
            "{model_identifier}, base units respelled and variable units left out"
        );
    }
    // The respelling changes nothing but those attributes.
    let xml =
        r#"<Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit><X A="1" unit="V" n="2"/>"#;
    assert_eq!(
        without_variable_units(&base_units_spelled_for_fmi_schema_0_8(xml)),
        r#"<Unit name="V"><BaseUnit kg="1" m="2" s="-3" a="-1"/></Unit><X A="1" n="2"/>"#
    );
}

/// The value reference of variable `name`, as the fmi crate reads the description.
fn vr(import: &Fmi3Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variables
        .find_by_name(name)
        .unwrap_or_else(|| panic!("{name} in modelDescription.xml"))
        .value_reference()
}

fn instance(import: &Fmi3Import, name: &str, event_mode_used: bool) -> InstanceCS {
    let mut instance = import
        .instantiate_cs(name, false, false, event_mode_used, false, &[])
        .expect("fmi3InstantiateCoSimulation");
    instance
        .enter_initialization_mode(None, 0.0, Some(1.0))
        .expect("fmi3EnterInitializationMode");
    instance
        .exit_initialization_mode()
        .expect("fmi3ExitInitializationMode");
    instance
}

#[test]
fn the_descriptions_read_by_the_fmi_crate_are_the_tables() {
    for (model_identifier, token) in [
        (
            "fmu_plant",
            fmi3::instantiation_token::<plant_fmu::PlantFmu>(),
        ),
        (
            "fmu_controller",
            fmi3::instantiation_token::<controller_fmu::ControllerFmu>(),
        ),
    ] {
        let import = import(model_identifier);
        let description = import.model_description();
        assert_eq!(description.fmi_version, "3.0");
        assert_eq!(description.instantiation_token, token);
        let table: Vec<(&str, bool)> = match model_identifier {
            "fmu_plant" => plant_fmu::table()
                .variables()
                .iter()
                .map(|v| (v.name, matches!(v.value, Value::Enumeration { .. })))
                .collect(),
            _ => controller_fmu::table()
                .variables()
                .iter()
                .map(|v| (v.name, matches!(v.value, Value::Enumeration { .. })))
                .collect(),
        };
        // time is 0, then every variable of the table in its order; the crate's ModelVariables
        // has no <Enumeration> child (fmi-schema 0.8.0 src/fmi3/variable/model_variables.rs) and,
        // not strict there, drops those variables without a word.
        let variables = &description.model_variables;
        assert_eq!(vr(&import, "time"), 0);
        for (position, (name, enumeration)) in table.iter().enumerate() {
            match variables.find_by_name(name) {
                Some(variable) if !enumeration => {
                    assert_eq!(variable.value_reference(), position as u32 + 1, "{name}")
                }
                None if *enumeration => {}
                other => panic!(
                    "{model_identifier} {name} (an enumeration: {enumeration}): read as {:?}",
                    other.map(|v| v.value_reference())
                ),
            }
        }
        let enumerations = table.iter().filter(|(_, e)| *e).count();
        assert_eq!(variables.len() + enumerations, table.len() + 1);
    }
}

#[test]
fn plant_fmu3_steps_like_the_pure_model() {
    // Same code, same compiler, same operations: the FMU's states agree with plant_model::step
    // to rounding (1e-12 relative allows for a different inlining/ordering in the cdylib).
    let plant = import("fmu_plant");
    let mut instance = instance(&plant, "plant", false);
    let u_ref = [vr(&plant, "U")];
    let out_refs = [vr(&plant, "q"), vr(&plant, "qd"), vr(&plant, "I")];
    let model = plant_fmu::PlantFmu::default();
    let mut state = model.state;
    let h = 1e-4;
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    for k in 0..2000 {
        let t = k as f64 * h;
        // A schedule of several volts, changing every 10 ms.
        let u = Vec3::new(
            3.0 * ((k / 100) as f64).sin(),
            -2.0 + (k / 100 % 3) as f64,
            1.5,
        );
        instance.set_float64(&u_ref, u.as_slice()).expect("set U");
        instance
            .do_step(
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
            .expect("fmi3DoStep");
        assert!(!event && !terminate && !early);
        assert_eq!(last, t + h);
        state = step(
            &model.params,
            t,
            h,
            &state,
            &PlantInputs {
                u,
                f_ext: Vec3::zeros(),
            },
        )
        .expect("pure step");
    }
    let mut values = [0.0; 9];
    instance
        .get_float64(&out_refs, &mut values)
        .expect("fmi3GetFloat64");
    let expected = state.to_vector();
    for (got, want) in values.iter().zip(expected.iter()) {
        assert!(
            (got - want).abs() <= 1e-12 * (1.0 + want.abs()),
            "FMU {got} vs pure model {want}"
        );
    }
    let mut time = [0.0];
    instance.get_float64(&[0], &mut time).expect("time");
    assert_eq!(time[0], 2000.0 * h);
}

#[test]
fn controller_fmu3_in_event_mode_at_t0_of_case1_reproduces_the_golden_first_row() {
    // The golden file carries 11 significant digits: 1e-9 relative is 100 times its rounding.
    let controller = import("fmu_controller");
    let golden = Golden::load("case1_cosim_h1e-4.csv.gz").expect("golden");
    assert_eq!(golden.column("time")[0], 0.0);
    // eventModeUsed: fmi3ExitInitializationMode leads to Event Mode, where a Get after a Set
    // evaluates the controller at the current time.
    let mut instance = instance(&controller, "controller", true);
    let inputs = [
        vr(&controller, "q"),
        vr(&controller, "qd"),
        vr(&controller, "I"),
    ];
    let case1_state = [-1.8, 0.8, -0.6, 0.0, 0.0, 0.0, 0.1, 0.1, 0.1];
    instance
        .set_float64(&inputs, &case1_state)
        .expect("set inputs");
    for (name, column) in [("U", "U"), ("T_d", "T_d"), ("u", "u")] {
        let mut values = [0.0; 3];
        instance
            .get_float64(&[vr(&controller, name)], &mut values)
            .expect("get outputs");
        for (i, value) in values.iter().enumerate() {
            let want = golden.column(&format!("{column}{}", i + 1))[0];
            let relative = (value - want).abs() / want.abs().max(1e-300);
            assert!(
                relative <= 1e-9,
                "{name}[{}]: {value} vs golden {want}",
                i + 1
            );
        }
    }
    instance.enter_step_mode().expect("fmi3EnterStepMode");
}
