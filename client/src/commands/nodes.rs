//! `sph nodes`: the server's nodes (`GET /v1/nodes`) as a table, or as the server's JSON.

use sph_proto::{NodeInfo, NodeList};
use time::format_description::well_known::Rfc3339;
use time::OffsetDateTime;

use super::Failure;
use crate::api::Api;

pub fn nodes(api: &Api, json: bool) -> Result<(), Failure> {
    let list = api.nodes()?;
    if json {
        println!("{}", serde_json::to_string(&list).unwrap_or_default());
    } else {
        print!("{}", node_table(&list, OffsetDateTime::now_utc()));
    }
    Ok(())
}

/// Seconds from the node's latest heartbeat to `now` (negative when the node's clock is ahead
/// of this one's); none for a time that is not RFC 3339.
fn heartbeat_age(node: &NodeInfo, now: OffsetDateTime) -> Option<f64> {
    let beat = OffsetDateTime::parse(&node.heartbeat, &Rfc3339).ok()?;
    Some((now - beat).as_seconds_f64())
}

/// The table `sph nodes` prints: a line saying what the server is, a header, then one row per
/// node with its running jobs' ids last.
fn node_table(list: &NodeList, now: OffsetDateTime) -> String {
    let mut out = if list.cluster {
        format!("cluster of {} live node(s)\n", list.nodes.len())
    } else {
        "standalone server (not a cluster node)\n".to_string()
    };
    let header = ["NODE", "ADDRESS", "SLOTS", "RUNNING", "HEARTBEAT", "JOBS"];
    let rows: Vec<[String; 6]> = list
        .nodes
        .iter()
        .map(|n| {
            let age = heartbeat_age(n, now).map_or_else(
                || format!("? ({})", n.heartbeat),
                |s| format!("{s:.1} s ago"),
            );
            [
                n.id.clone(),
                n.address.clone(),
                n.slots.to_string(),
                n.running.len().to_string(),
                age,
                n.running.join(","),
            ]
        })
        .collect();
    let mut widths = header.map(str::len);
    for row in &rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let mut line = |cells: [&str; 6]| {
        let mut text = String::new();
        for (i, (cell, w)) in cells.iter().zip(widths).enumerate() {
            let pad = w.saturating_sub(cell.chars().count());
            match i {
                // Numbers right-aligned, text left-aligned; the last column is not padded.
                2 | 3 => text.push_str(&format!("{}{cell}  ", " ".repeat(pad))),
                5 => text.push_str(cell),
                _ => text.push_str(&format!("{cell}{}  ", " ".repeat(pad))),
            }
        }
        out.push_str(text.trim_end());
        out.push('\n');
    };
    line(header);
    for row in &rows {
        line(row.each_ref().map(String::as_str));
    }
    if list.nodes.is_empty() {
        out.push_str("no live nodes\n");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node(id: &str, running: &[&str], heartbeat: &str) -> NodeInfo {
        NodeInfo {
            id: id.into(),
            address: "127.0.0.1:8081".into(),
            slots: 2,
            running: running.iter().map(|s| s.to_string()).collect(),
            started: "2025-01-01T00:00:00Z".into(),
            heartbeat: heartbeat.into(),
        }
    }

    fn at(text: &str) -> OffsetDateTime {
        OffsetDateTime::parse(text, &Rfc3339).unwrap()
    }

    #[test]
    fn rows_line_up_with_the_header_and_show_the_age() {
        let list = NodeList {
            cluster: true,
            nodes: vec![
                node("a", &["J1", "J2"], "2025-01-01T00:00:09.5Z"),
                node("node-long-name", &[], "2025-01-01T00:00:07Z"),
            ],
        };
        let table = node_table(&list, at("2025-01-01T00:00:10Z"));
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(lines[0], "cluster of 2 live node(s)");
        assert!(lines[1].starts_with("NODE            ADDRESS"), "{table}");
        let column = |l: &str| l.find("127.0.0.1").unwrap();
        assert_eq!(column(lines[2]), column(lines[3]), "{table}");
        assert_eq!(column(lines[2]), lines[1].find("ADDRESS").unwrap());
        assert!(
            lines[2].contains("0.5 s ago") && lines[2].ends_with("J1,J2"),
            "{table}"
        );
        assert!(lines[3].contains("3.0 s ago"), "{table}");
        // The running count sits right-aligned under its header.
        let end = lines[1].find("RUNNING").unwrap() + "RUNNING".len();
        assert_eq!(&lines[2][end - 1..end], "2", "{table}");
        assert_eq!(&lines[3][end - 1..end], "0", "{table}");
    }

    #[test]
    fn a_standalone_server_and_an_unreadable_heartbeat_say_so() {
        let list = NodeList {
            cluster: false,
            nodes: vec![node("standalone", &[], "yesterday")],
        };
        let table = node_table(&list, at("2025-01-01T00:00:10Z"));
        assert!(table.starts_with("standalone server"), "{table}");
        assert!(table.contains("? (yesterday)"), "{table}");
        let empty = NodeList {
            cluster: true,
            nodes: vec![],
        };
        assert!(node_table(&empty, at("2025-01-01T00:00:10Z")).ends_with("no live nodes\n"));
    }
}
