//! FMI 3.0's `terminalsAndIcons/terminalsAndIcons.xml`, parsed back attribute by attribute
//! (`fmi3TerminalsAndIcons.xsd`, `fmi3Terminal.xsd`), and the lint of terminals.

mod common;

use common::{parse, toy_default, Toy, TOY, TOY_INFO, TOY_VARIABLES};
use model_description::fmi3::{
    model_description_xml, terminals_and_icons_xml, MATCHING_RULE, TERMINALS_AND_ICONS_PATH,
    VARIABLE_KIND,
};
use model_description::lint::problems;
use model_description::{ModelInfo, Terminal, VariableTable};

#[test]
fn root_and_terminals_in_schema_order() {
    let xml = terminals_and_icons_xml(&TOY);
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"));
    assert!(xml.ends_with(">\n"), "one final newline");
    let root = parse(&xml);
    assert_eq!(root.name, "fmiTerminalsAndIcons");
    assert_eq!(
        root.attributes,
        [("fmiVersion".to_owned(), "3.0".to_owned())]
    );
    // fmi3TerminalsAndIcons.xsd: GraphicalRepresentation?, Terminals?, Annotations?.
    assert_eq!(root.child_names(), ["Terminals"]);
    let terminals = root.child("Terminals");
    assert_eq!(terminals.child_names(), ["Terminal", "Terminal"]);
    assert_eq!(
        TERMINALS_AND_ICONS_PATH,
        "terminalsAndIcons/terminalsAndIcons.xml"
    );
}

#[test]
fn each_terminal_attribute_by_attribute() {
    let root = parse(&terminals_and_icons_xml(&TOY));
    let terminals: Vec<_> = root.child("Terminals").children.iter().collect();
    // By hand from common::TOY_TERMINALS.
    let expected = [
        (
            "commands",
            "org.example.toy.commands",
            "what the toy is told (inputs)",
            vec!["command", "measured"],
        ),
        (
            "results",
            "org.example.toy.results",
            "what the toy says & computes (outputs)",
            vec!["position", "velocity", "norm"],
        ),
    ];
    assert_eq!(terminals.len(), expected.len());
    for (terminal, (name, kind, description, members)) in terminals.iter().zip(&expected) {
        // fmi3Terminal.xsd attributes: name, matchingRule, terminalKind, description.
        assert_eq!(
            terminal.attribute_names(),
            ["name", "matchingRule", "terminalKind", "description"]
        );
        assert_eq!(terminal.attribute("name"), Some(*name));
        assert_eq!(terminal.attribute("matchingRule"), Some("plug"));
        assert_eq!(terminal.attribute("terminalKind"), Some(*kind));
        assert_eq!(terminal.attribute("description"), Some(*description));
        // Members only: no nested terminals, no stream members, no graphics.
        let names: Vec<&str> = terminal
            .children
            .iter()
            .map(|member| {
                assert_eq!(member.name, "TerminalMemberVariable");
                assert_eq!(
                    member.attribute_names(),
                    ["variableName", "memberName", "variableKind"]
                );
                // memberName equal to variableName, so the plug matches q to q.
                assert_eq!(
                    member.attribute("memberName"),
                    member.attribute("variableName")
                );
                assert_eq!(member.attribute("variableKind"), Some("signal"));
                member.required("variableName")
            })
            .collect();
        assert_eq!(&names, members, "{name}");
    }
    assert_eq!(MATCHING_RULE, "plug");
    assert_eq!(VARIABLE_KIND, "signal");
}

#[test]
fn members_name_variables_of_the_fmi3_description() {
    let terminals = parse(&terminals_and_icons_xml(&TOY));
    let description = parse(&model_description_xml(&TOY));
    let names: Vec<&str> = description
        .child("ModelVariables")
        .children
        .iter()
        .map(|v| v.required("name"))
        .collect();
    for terminal in &terminals.child("Terminals").children {
        for member in &terminal.children {
            let name = member.required("variableName");
            assert!(
                names.contains(&name),
                "{name} is not in the FMI 3.0 description"
            );
        }
    }
}

static ONE_TERMINAL: [Terminal; 1] = [Terminal {
    name: "out",
    kind: "org.example.out",
    description: "a < b",
    members: &["norm"],
}];

static ONE_TERMINAL_TABLE: VariableTable<Toy> = VariableTable::new(
    ModelInfo {
        terminals: &ONE_TERMINAL,
        ..TOY_INFO
    },
    toy_default,
    &TOY_VARIABLES,
);

static NO_TERMINALS_TABLE: VariableTable<Toy> = VariableTable::new(
    ModelInfo {
        terminals: &[],
        ..TOY_INFO
    },
    toy_default,
    &TOY_VARIABLES,
);

#[test]
fn bytes_are_deterministic_and_as_written_here() {
    assert_eq!(terminals_and_icons_xml(&TOY), terminals_and_icons_xml(&TOY));
    // The whole file, by hand: two-space indentation, escaped text, one final newline.
    assert_eq!(
        terminals_and_icons_xml(&ONE_TERMINAL_TABLE),
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <fmiTerminalsAndIcons fmiVersion=\"3.0\">\n  \
         <Terminals>\n    \
         <Terminal name=\"out\" matchingRule=\"plug\" terminalKind=\"org.example.out\" \
         description=\"a &lt; b\">\n      \
         <TerminalMemberVariable variableName=\"norm\" memberName=\"norm\" \
         variableKind=\"signal\"/>\n    \
         </Terminal>\n  \
         </Terminals>\n\
         </fmiTerminalsAndIcons>\n"
    );
}

#[test]
fn without_terminals_the_file_is_the_bare_root() {
    // <Terminals> must hold at least one <Terminal>, so it is left out.
    let xml = terminals_and_icons_xml(&NO_TERMINALS_TABLE);
    assert_eq!(
        xml,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiTerminalsAndIcons fmiVersion=\"3.0\"/>\n"
    );
    assert!(parse(&xml).children.is_empty());
}

static BAD_TERMINALS: [Terminal; 4] = [
    Terminal {
        name: "empty",
        kind: "org.example.empty",
        description: "no members",
        members: &[],
    },
    Terminal {
        name: "commands",
        kind: "org.example.commands",
        description: "a member that does not exist",
        members: &["command", "nowhere"],
    },
    Terminal {
        name: "commands",
        kind: "org.example.commands",
        description: "the same name again, with an FMI 2.0 element name",
        members: &["position[2]"],
    },
    Terminal {
        name: "twice",
        kind: "org.example.twice",
        description: "one member twice",
        members: &["norm", "weights", "norm"],
    },
];

static BAD_TERMINALS_TABLE: VariableTable<Toy> = VariableTable::new(
    ModelInfo {
        terminals: &BAD_TERMINALS,
        ..TOY_INFO
    },
    toy_default,
    &TOY_VARIABLES,
);

#[test]
fn the_lint_finds_bad_terminals() {
    assert_eq!(problems(&TOY), Vec::<String>::new());
    assert_eq!(problems(&ONE_TERMINAL_TABLE), Vec::<String>::new());
    assert_eq!(problems(&NO_TERMINALS_TABLE), Vec::<String>::new());
    let found = problems(&BAD_TERMINALS_TABLE);
    let text = found.join("\n");
    let expected = [
        "terminal \"empty\" has no member",
        "terminal \"commands\": member \"nowhere\" is not a variable",
        "terminal name \"commands\" is used twice (terminals 2 and 3)",
        "terminal \"commands\": member \"position[2]\" is an FMI 2.0 name; terminals exist in \
         FMI 3.0 only, where it is an element of \"position\": name \"position\" instead",
        "terminal \"twice\": member \"norm\" is listed twice",
    ];
    for fragment in expected {
        assert_eq!(
            found.iter().filter(|p| p.contains(fragment)).count(),
            1,
            "{fragment:?} in:\n{text}"
        );
    }
    // Nothing else: an FMI 3.0-only member (weights) is fine in an FMI 3.0 terminal.
    assert_eq!(found.len(), expected.len(), "{text}");
}
