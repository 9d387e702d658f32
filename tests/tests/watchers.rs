//! Two WebSocket watchers of one job, one joining late: identical, contiguous step sequences
//! ending in `succeeded`, and the same last diagnostics as the MCAP recording.

use sph_e2e as common;

use sph_proto::{JobStatus, StreamMessage};

fn steps(msgs: &[StreamMessage]) -> Vec<u64> {
    msgs.iter()
        .filter_map(|m| match m {
            StreamMessage::Diagnostics(d) => Some(d.step),
            _ => None,
        })
        .collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn two_watchers_one_late_see_the_same_contiguous_steps() {
    let server = std::sync::Arc::new(
        tokio::task::spawn_blocking(common::Server::start)
            .await
            .unwrap(),
    );
    // Four times the preset's resolution: ~3000 steps, long enough to join in the middle.
    let case = common::sod_respaced(0.25);
    let job = {
        let server = server.clone();
        tokio::task::spawn_blocking(move || server.submit(&case))
            .await
            .unwrap()
    };
    let stream = server.ws(&format!("/v1/jobs/{}/stream", job.id));
    let (half_tx, half_rx) = tokio::sync::oneshot::channel::<()>();
    let mut half_tx = Some(half_tx);
    let t_end = job.t_end;
    let early = tokio::spawn({
        let stream = stream.clone();
        async move {
            common::read_all(&stream, |m| {
                if let StreamMessage::Diagnostics(d) = m {
                    if d.t >= 0.5 * t_end {
                        if let Some(tx) = half_tx.take() {
                            let _ = tx.send(());
                        }
                    }
                }
            })
            .await
        }
    });
    half_rx.await.unwrap();
    let late = common::read_all(&stream, |_| {}).await;
    let early = early.await.unwrap();

    let (se, sl) = (steps(&early), steps(&late));
    assert!(se.len() > 1000, "only {} steps", se.len());
    assert_eq!(
        se,
        (0..se.len() as u64).collect::<Vec<_>>(),
        "early watcher: steps not contiguous"
    );
    assert_eq!(se, sl, "the late watcher saw a different sequence");
    assert_eq!(early, late, "the two watchers received different messages");
    match early.last().unwrap() {
        StreamMessage::Status(s) => assert_eq!(s.status, JobStatus::Succeeded),
        m => panic!("the stream ended with {m:?}"),
    }

    // The last diagnostics equal the recording's.
    let id = job.id.clone();
    let rec = tokio::task::spawn_blocking(move || {
        let path = server.download(&id);
        sph_runner::recording::read(&path).unwrap()
    })
    .await
    .unwrap();
    let last_stream = early.iter().rev().find_map(|m| match m {
        StreamMessage::Diagnostics(d) => Some(*d),
        _ => None,
    });
    assert_eq!(last_stream, rec.diagnostics.last().copied());
    assert_eq!(rec.diagnostics.len(), se.len());
}
