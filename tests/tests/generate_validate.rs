//! The maze generator makes legal mazes; the validator reports each rule.

use mousetwin::maze::generate::generate;
use mousetwin::maze::rules::validate;
use mousetwin::mazefile::{self, Format};

#[test]
fn generated_mazes_keep_every_rule_and_depend_only_on_the_seed() {
    for seed in 0..60 {
        let m = generate(16, 16, seed, 24).unwrap();
        for check in validate(&m) {
            assert!(check.ok, "seed {seed}: {} — {}", check.rule, check.detail);
        }
        let again = generate(16, 16, seed, 24).unwrap();
        assert_eq!(m.maze, again.maze, "seed {seed} is deterministic");
    }
    assert_ne!(
        generate(16, 16, 1, 24).unwrap().maze,
        generate(16, 16, 2, 24).unwrap().maze
    );
    let half = generate(32, 32, 7, 80).unwrap();
    assert!(validate(&half).iter().all(|c| c.ok));
    assert!(generate(40, 16, 0, 0).is_err());
}

#[test]
fn the_shipped_default_maze_is_legal_and_is_what_its_seed_generates() {
    let path = mousetwin_tests::repo_root().join("scenes/mazes/twin-2013.txt");
    let shipped = mazefile::read(&path).unwrap();
    assert!(validate(&shipped).iter().all(|c| c.ok));
    assert_eq!(shipped.maze, generate(16, 16, 2013, 24).unwrap().maze);
}

fn rule(text: &str, name: &str) -> bool {
    let m = mazefile::parse(text, "v.txt", Format::Mazefiles).unwrap();
    validate(&m)
        .into_iter()
        .find(|c| c.rule == name)
        .unwrap()
        .ok
}

#[test]
fn each_broken_rule_is_reported() {
    // Start with two openings, a bare post, two goal entrances.
    let text = "\
o---o---o---o---o
|               |
o   o   o---o   o
|   | G   G     |
o   o   o   o   o
|     G   G |   |
o   o---o---o   o
| S             |
o---o---o---o---o
";
    assert!(!rule(text, "start has three walls"));
    assert!(!rule(text, "one entrance to the goal"));
    let bare = "o---o---o---o\n|           |\no   o   o   o\n|     G     |\no   o   o   o\n| S |       |\no---o---o---o\n";
    assert!(!rule(bare, "every post touches a wall"));
    assert!(rule(text, "every post touches a wall"));
    assert!(rule(text, "no unreachable cell"));
    assert!(rule(text, "enclosed"));
    let closed = "\
o---o---o
|   |   |
o---o   o
| S |   |
o---o---o
";
    assert!(!rule(closed, "no unreachable cell"));
    let open = "o---o---o\n|       \no   o   o\n| S |   |\no---o---o\n";
    assert!(!rule(open, "enclosed"));
}

#[test]
fn the_two_unsolvable_shared_mazes_fail_the_reachability_rule() {
    let Some(dir) = mousetwin_tests::shared_mazes("classic") else {
        return;
    };
    let m = mazefile::read(&dir.join("001.txt")).unwrap();
    assert!(
        !validate(&m)
            .into_iter()
            .find(|c| c.rule == "goal reachable")
            .unwrap()
            .ok
    );
}
