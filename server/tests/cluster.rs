//! Cluster mode end to end: real `sphd --cluster` nodes on a `nats-server -js` of the test's
//! own (a free loopback port, a temporary store). Jobs finish exactly once with recordings
//! equal to a standalone run's, through a node killed (SIGKILL) or frozen past its lease
//! (SIGSTOP, then SIGCONT: the stale node writes nothing), NATS killed and restarted, and
//! every request served by any node. Skipped, saying so, without `nats-server`, unless
//! `SPH_REQUIRE_NATS=1` (CI), when that is a failure.

mod common;
#[path = "cluster/harness.rs"]
mod harness;

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use common::{assert_same_recording, uninterrupted};
use harness::{download, owner, submit, succeeded, wait_finished, wait_for, Cluster, Node};
use sph_proto::{JobStatus, StreamMessage};
use sph_runner::recording;

/// The 2D dam break preset, to `end`.
fn dam_break(end: f64) -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../cases/dam_break_2d.json");
    let mut case: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    case["time"]["end"] = serde_json::json!(end);
    case.to_string()
}

/// Every message of the job's stream through `node`, to its close.
async fn watch(node: &Node, id: &str) -> Vec<StreamMessage> {
    common::watch(&node.ws(&format!("/v1/jobs/{id}/stream")))
        .await
        .0
}

/// The stream's diagnostics are every step once, in order, and it ends with `status`.
fn assert_contiguous(messages: &[StreamMessage], steps: u64, status: JobStatus) {
    let got = common::steps(messages);
    assert_eq!(
        got,
        (0..=steps).collect::<Vec<_>>(),
        "every step once, in order"
    );
    assert_eq!(common::final_status(messages), status);
    let terminal = messages
        .iter()
        .filter(|m| matches!(m, StreamMessage::Status(s) if s.status.is_terminal()))
        .count();
    assert_eq!(terminal, 1, "one terminal status");
}

/// Waits until the job has a checkpoint stored in the cluster past `step`, and returns the
/// name of the node that claimed it last (from the nodes' logs).
async fn running_with_checkpoint(
    http: &reqwest::Client,
    nodes: &[Node],
    id: &str,
    step: u64,
) -> String {
    let info = wait_for(http, &nodes[0], id, Duration::from_secs(60), |j| {
        j.status.is_terminal()
            || (j.status == JobStatus::Running && j.checkpoint.is_some_and(|c| c.step >= step))
    })
    .await;
    assert!(
        !info.status.is_terminal(),
        "the job ended before the test could interrupt it"
    );
    // The mirror stores the checkpoint right after the record names it.
    tokio::time::sleep(Duration::from_millis(300)).await;
    claimant(nodes, id).expect("a node claimed the job")
}

/// The node whose log says it claimed `id` last.
fn claimant(nodes: &[Node], id: &str) -> Option<String> {
    nodes
        .iter()
        .filter_map(|n| {
            n.log_lines(&["claimed", id])
                .last()
                .map(|l| (l[..27].to_string(), n.name.clone()))
        })
        .max()
        .map(|(_, name)| name)
}

fn node_named<'a>(nodes: &'a mut [Node], name: &str) -> &'a mut Node {
    nodes.iter_mut().find(|n| n.name == name).unwrap()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn thirty_jobs_on_three_nodes_finish_once_each_as_a_standalone_run() {
    let Some(Cluster {
        dir,
        nats: _nats,
        nodes,
    }) = Cluster::start(&["a", "b", "c"], &[])
    else {
        return;
    };
    let case = dam_break(0.01);
    let want = uninterrupted(&case, dir.path());
    let http = reqwest::Client::new();
    let mut ids = Vec::new();
    for i in 0..30 {
        ids.push(submit(&http, &nodes[i % 3], &case).await.id);
    }
    for (i, id) in ids.iter().enumerate() {
        let info = wait_finished(&http, &nodes[(i + 1) % 3], id, Duration::from_secs(120)).await;
        assert!(succeeded(&info), "{info:?}");
        let path = download(&http, &nodes[(i + 2) % 3], id, dir.path()).await;
        assert_same_recording(&recording::read(&path).unwrap(), &want);
        let messages = watch(&nodes[i % 3], id).await;
        assert_contiguous(
            &messages,
            want.diagnostics.len() as u64 - 1,
            JobStatus::Succeeded,
        );
    }
    // Exactly once: one completion per job over all nodes, and every node took some.
    let mut completions: BTreeMap<&str, usize> = BTreeMap::new();
    for node in &nodes {
        let lines = node.log_lines(&["job completed in the cluster"]);
        assert!(!lines.is_empty(), "node {} ran no job", node.name);
        for id in &ids {
            *completions.entry(id.as_str()).or_default() +=
                lines.iter().filter(|l| l.contains(id.as_str())).count();
        }
    }
    assert!(completions.values().all(|&n| n == 1), "{completions:?}");
    let list: sph_proto::JobList = http
        .get(nodes[1].url("/v1/jobs?limit=100"))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert_eq!(list.jobs.len(), 30);
    let listed = harness::nodes(&http, &nodes[2]).await;
    assert!(listed.cluster);
    assert_eq!(
        listed
            .nodes
            .iter()
            .map(|n| n.id.as_str())
            .collect::<Vec<_>>(),
        ["a", "b", "c"]
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_killed_node_s_job_moves_and_a_watcher_elsewhere_sees_every_step_once() {
    let Some(Cluster {
        dir,
        nats: _nats,
        mut nodes,
    }) = Cluster::start(&["a", "b", "c"], &[])
    else {
        return;
    };
    let case = dam_break(0.6);
    let want = uninterrupted(&case, dir.path());
    let http = reqwest::Client::new();
    let id = submit(&http, &nodes[0], &case).await.id;
    let first = running_with_checkpoint(&http, &nodes, &id, 200).await;
    // A watcher on a node that is not the owner, from the first message.
    let watcher_node = nodes.iter().position(|n| n.name != first).unwrap();
    let watcher = {
        let url = nodes[watcher_node].ws(&format!("/v1/jobs/{id}/stream"));
        tokio::spawn(async move { common::watch(&url).await.0 })
    };
    tokio::time::sleep(Duration::from_millis(200)).await;
    let killed_at = Instant::now();
    node_named(&mut nodes, &first).kill();
    let alive: Vec<&Node> = nodes.iter().filter(|n| n.name != first).collect();
    let moved = wait_for(&http, alive[0], &id, Duration::from_secs(60), |j| {
        j.resumed.iter().any(|r| r.why == "moved")
    })
    .await;
    println!(
        "moved from {first} after {:.1} s, resumed from step {}",
        killed_at.elapsed().as_secs_f64(),
        moved.resumed[0].from_step
    );
    let second = claimant(&nodes, &id);
    let info = wait_finished(&http, alive[1], &id, Duration::from_secs(120)).await;
    assert!(succeeded(&info), "{info:?}");
    println!("second owner {second:?}");
    for node in &alive {
        let path = download(&http, node, &id, dir.path()).await;
        assert_same_recording(&recording::read(&path).unwrap(), &want);
    }
    let seen = tokio::time::timeout(Duration::from_secs(30), watcher)
        .await
        .unwrap()
        .unwrap();
    assert_contiguous(
        &seen,
        want.diagnostics.len() as u64 - 1,
        JobStatus::Succeeded,
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_node_frozen_past_its_lease_is_fenced_and_writes_nothing() {
    let Some(Cluster {
        dir,
        nats: _nats,
        nodes,
    }) = Cluster::start(&["a", "b"], &[])
    else {
        return;
    };
    let case = dam_break(0.6);
    let want = uninterrupted(&case, dir.path());
    let http = reqwest::Client::new();
    let id = submit(&http, &nodes[0], &case).await.id;
    let first = running_with_checkpoint(&http, &nodes, &id, 200).await;
    let (frozen, other) = if nodes[0].name == first {
        (&nodes[0], &nodes[1])
    } else {
        (&nodes[1], &nodes[0])
    };
    frozen.freeze();
    // Past the lease, the other node claims the job and resumes it.
    wait_for(&http, other, &id, Duration::from_secs(60), |j| {
        j.resumed.iter().any(|r| r.why == "moved")
    })
    .await;
    tokio::time::sleep(Duration::from_millis(500)).await;
    frozen.thaw();
    let info = wait_finished(&http, other, &id, Duration::from_secs(120)).await;
    assert!(succeeded(&info), "{info:?}");
    // The thawed node finds its claim lost and stops its run without completing it.
    let deadline = Instant::now() + Duration::from_secs(20);
    while frozen.log_lines(&["this run stops", &id]).is_empty() {
        assert!(
            Instant::now() < deadline,
            "the frozen node did not stop its stale run"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    assert!(frozen
        .log_lines(&["job completed in the cluster", &id])
        .is_empty());
    assert_eq!(
        other
            .log_lines(&["job completed in the cluster", &id])
            .len(),
        1
    );
    for node in [frozen, other] {
        let path = download(&http, node, &id, dir.path()).await;
        assert_same_recording(&recording::read(&path).unwrap(), &want);
        let messages = watch(node, &id).await;
        assert_contiguous(
            &messages,
            want.diagnostics.len() as u64 - 1,
            JobStatus::Succeeded,
        );
    }
    // The heartbeats, a second apart, stop listing the finished job.
    let deadline = Instant::now() + Duration::from_secs(5);
    while owner(&http, other, &id).await.is_some() {
        assert!(
            Instant::now() < deadline,
            "a node still lists the finished job as running"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn nats_killed_and_restarted_mid_run_loses_nothing() {
    let Some(Cluster {
        dir,
        mut nats,
        nodes,
    }) = Cluster::start(&["a", "b"], &[])
    else {
        return;
    };
    let case = dam_break(0.6);
    let want = uninterrupted(&case, dir.path());
    let http = reqwest::Client::new();
    let id = submit(&http, &nodes[0], &case).await.id;
    let queued = submit(&http, &nodes[1], &dam_break(0.02)).await.id;
    running_with_checkpoint(&http, &nodes, &id, 100).await;
    nats.kill();
    tokio::time::sleep(Duration::from_secs(1)).await;
    nats.restart();
    for job in [&id, &queued] {
        let info = wait_finished(&http, &nodes[1], job, Duration::from_secs(120)).await;
        assert!(succeeded(&info), "{info:?}");
    }
    for node in &nodes {
        let path = download(&http, node, &id, dir.path()).await;
        assert_same_recording(&recording::read(&path).unwrap(), &want);
        let messages = watch(node, &id).await;
        assert_contiguous(
            &messages,
            want.diagnostics.len() as u64 - 1,
            JobStatus::Succeeded,
        );
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn cancel_delete_download_and_replay_from_a_node_that_is_not_the_owner() {
    let Some(Cluster {
        dir,
        nats: _nats,
        nodes,
    }) = Cluster::start(&["a", "b"], &[])
    else {
        return;
    };
    let http = reqwest::Client::new();
    let long = dam_break(5.0);
    let running = submit(&http, &nodes[0], &long).await.id;
    let other = submit(&http, &nodes[0], &long).await.id;
    let queued = submit(&http, &nodes[0], &long).await.id;
    for id in [&running, &other] {
        wait_for(&http, &nodes[0], id, Duration::from_secs(30), |j| {
            j.status == JobStatus::Running && j.step > 20
        })
        .await;
    }
    // The third waits for a slot: cancelled at once, by any node.
    let r = http
        .post(nodes[1].url(&format!("/v1/jobs/{queued}/cancel")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), reqwest::StatusCode::ACCEPTED);
    let info: sph_proto::JobInfo = r.json().await.unwrap();
    assert_eq!(info.status, JobStatus::Cancelled, "{info:?}");
    // A running one, from the node that does not run it.
    let owner_name = claimant(&nodes, &running).unwrap();
    let via = nodes.iter().find(|n| n.name != owner_name).unwrap();
    let asked = Instant::now();
    let r = http
        .post(via.url(&format!("/v1/jobs/{running}/cancel")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), reqwest::StatusCode::ACCEPTED);
    let owner_node = nodes.iter().find(|n| n.name == owner_name).unwrap();
    let deadline = Instant::now() + Duration::from_secs(1);
    while owner_node
        .log_lines(&["cancellation requested", &running])
        .is_empty()
    {
        assert!(
            Instant::now() < deadline,
            "the cancel did not reach the owner within a second"
        );
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    println!(
        "the owner heard the cancel after {:.0} ms",
        asked.elapsed().as_secs_f64() * 1e3
    );
    let info = wait_finished(&http, via, &running, Duration::from_secs(30)).await;
    assert_eq!(info.status, JobStatus::Cancelled);
    // Its recording and replay, from the node that did not run it.
    let path = download(&http, via, &running, dir.path()).await;
    let got = recording::read(&path).unwrap();
    let statuses: Vec<_> = got.statuses.iter().map(|s| s.status).collect();
    assert_eq!(statuses, [JobStatus::Running, JobStatus::Cancelled]);
    let replay = common::watch(&via.ws(&format!("/v1/jobs/{running}/replay?speed=0")))
        .await
        .0;
    assert_eq!(common::steps(&replay).len(), got.diagnostics.len());
    assert_eq!(common::final_status(&replay), JobStatus::Cancelled);
    // Deleted through the other node: gone everywhere.
    let r = http
        .delete(owner_node.url(&format!("/v1/jobs/{running}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), reqwest::StatusCode::NO_CONTENT);
    for node in &nodes {
        let r = http
            .get(node.url(&format!("/v1/jobs/{running}")))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), reqwest::StatusCode::NOT_FOUND);
        let r = http
            .get(node.url(&format!("/v1/jobs/{running}/recording")))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), reqwest::StatusCode::NOT_FOUND);
    }
    // A running job cannot be deleted; a queued one's stream ends cancelled.
    let r = http
        .delete(nodes[1].url(&format!("/v1/jobs/{other}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), reqwest::StatusCode::CONFLICT);
    let stream = watch(&nodes[1], &queued).await;
    assert_eq!(common::final_status(&stream), JobStatus::Cancelled);
    let r = http
        .post(nodes[1].url(&format!("/v1/jobs/{other}/cancel")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), reqwest::StatusCode::ACCEPTED);
    wait_finished(&http, &nodes[0], &other, Duration::from_secs(30)).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_node_that_leaves_hands_its_job_back_at_a_checkpoint_without_waiting_for_the_lease() {
    // A lease far longer than the test: only a hand-back moves the job in time.
    let flags = ["--cluster-lease-seconds", "600"];
    let Some(Cluster {
        dir,
        nats: _nats,
        mut nodes,
    }) = Cluster::start(&["a", "b"], &flags)
    else {
        return;
    };
    let case = dam_break(0.6);
    let want = uninterrupted(&case, dir.path());
    let http = reqwest::Client::new();
    let id = submit(&http, &nodes[0], &case).await.id;
    let first = running_with_checkpoint(&http, &nodes, &id, 200).await;
    let leaving = node_named(&mut nodes, &first);
    leaving.terminate();
    assert_eq!(leaving.log_lines(&["handed back", &id]).len(), 1);
    let left = nodes.iter().find(|n| n.name != first).unwrap();
    let info = wait_finished(&http, left, &id, Duration::from_secs(60)).await;
    assert!(succeeded(&info), "{info:?}");
    assert!(info.resumed.iter().any(|r| r.why == "moved"), "{info:?}");
    let path = download(&http, left, &id, dir.path()).await;
    assert_same_recording(&recording::read(&path).unwrap(), &want);
    let listed = harness::nodes(&http, left).await;
    assert_eq!(
        listed
            .nodes
            .iter()
            .map(|n| n.id.as_str())
            .collect::<Vec<_>>(),
        [left.name.as_str()],
        "the node that left is no longer listed"
    );
}
