//! The campaign-key table of docs/campaigns.md (the table after
//! `<!-- campaign keys -->`) names exactly the keys a campaign file takes:
//! every documented key is accepted by the parser (which refuses unknown
//! keys), and every key of the parsed file — serialised, so a field that is
//! absent still shows as null — is documented.

use finepoint_runtime::campaign::CampaignFile;
use std::collections::BTreeSet;
use std::path::Path;

/// The documented keys, `sweep[].key` style, in table order.
fn documented() -> Vec<String> {
    let page = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/campaigns.md")).unwrap();
    let marker = "<!-- campaign keys -->";
    let start = page.find(marker).expect("docs/campaigns.md has the campaign keys table") + marker.len();
    let mut keys = Vec::new();
    for line in page[start..].lines().skip_while(|l| l.trim().is_empty()).skip(2) {
        let Some(row) = line.strip_prefix('|') else { break };
        let cell = row.split('|').next().unwrap();
        keys.extend(cell.split(',').map(|k| k.trim().trim_matches('`').to_string()).filter(|k| !k.is_empty()));
    }
    keys
}

/// An example value for a documented key, written here by hand.
fn example(key: &str) -> &'static str {
    match key {
        "name" => "\"c\"",
        "kind" => "\"closed_loop\"",
        "description" => "\"d\"",
        "scenario" => "\"../paper-demo.toml\"",
        "set" => "[\"controller.horizon=30\"]",
        "seed" => "7",
        "trials_per_level" => "3",
        "orbit.epoch_first" => "\"2014-01-01T00:00:00Z\"",
        "orbit.epoch_last" => "\"2015-01-01T00:00:00Z\"",
        "sweep[].key" => "\"telescope.noise.sigma_arcsec\"",
        "sweep[].values" => "[0.1, 0.2]",
        "sweep[].geometric" => "{ first = 0.1, ratio = 2.0, count = 2, scale = 1.0 }",
        "sweep[].also" => "[{ key = \"telescope.outlier_arcsec\", scale = 100.0 }]",
        "requirements.*" => "",
        _ => "1.5",
    }
}

/// A campaign file setting every documented key.
fn full_file(keys: &[String]) -> String {
    let mut top = String::new();
    let mut tables: Vec<(String, String)> = Vec::new();
    for key in keys {
        let value = example(key);
        if value.is_empty() {
            continue;
        }
        let (table, name) = match key.split_once('.') {
            Some((t, n)) => (t.to_string(), n.to_string()),
            None => (String::new(), key.clone()),
        };
        if table.is_empty() {
            top += &format!("{name} = {value}\n");
        } else {
            let table = if table == "sweep[]" { "[[sweep]]".to_string() } else { format!("[{table}]") };
            match tables.iter_mut().find(|(t, _)| *t == table) {
                Some((_, body)) => *body += &format!("{name} = {value}\n"),
                None => tables.push((table, format!("{name} = {value}\n"))),
            }
        }
    }
    top += "[requirements]\nrms_los_max_arcsec = 1.0\n";
    for (t, body) in tables {
        top += &format!("{t}\n{body}");
    }
    top
}

/// Leaf keys of a JSON value: objects recursed with `.`, arrays of objects
/// with `[]`.
fn leaves(prefix: &str, v: &serde_json::Value, out: &mut BTreeSet<String>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, v) in m {
                let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                leaves(&key, v, out);
            }
        }
        serde_json::Value::Array(a) if a.iter().any(|e| e.is_object()) => {
            for e in a {
                leaves(&format!("{prefix}[]"), e, out);
            }
        }
        _ => {
            out.insert(prefix.to_string());
        }
    }
}

/// `leaf` is covered by the documented `doc` (itself, or inside it).
fn covers(doc: &str, leaf: &str) -> bool {
    let doc = doc.trim_end_matches(".*");
    leaf == doc || leaf.starts_with(&format!("{doc}.")) || leaf.starts_with(&format!("{doc}[]"))
}

#[test]
fn the_table_names_exactly_the_keys_of_a_campaign_file() {
    let keys = documented();
    assert!(keys.len() > 20, "{keys:?}");
    let text = full_file(&keys);
    let file: CampaignFile =
        toml::from_str(&text).unwrap_or_else(|e| panic!("a documented key is not a campaign key: {e}\n{text}"));
    let mut found = BTreeSet::new();
    leaves("", &serde_json::to_value(&file).unwrap(), &mut found);
    let undocumented: Vec<_> = found.iter().filter(|leaf| !keys.iter().any(|d| covers(d, leaf))).collect();
    assert!(undocumented.is_empty(), "campaign keys missing from docs/campaigns.md: {undocumented:?}");
    let unused: Vec<_> = keys.iter().filter(|d| !found.iter().any(|leaf| covers(d, leaf))).collect();
    assert!(unused.is_empty(), "documented keys the campaign file does not hold: {unused:?}");
}

#[test]
fn an_unknown_key_is_caught() {
    // The check's own premise: a key the table might name wrongly is refused.
    let mut keys = documented();
    keys.push("orbit.altitude_km".to_string());
    assert!(toml::from_str::<CampaignFile>(&full_file(&keys)).is_err());
}
