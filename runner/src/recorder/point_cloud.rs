//! A frame as a `foxglove.PointCloud` (layout in [`sph_proto::mcap_layout`]).

use foxglove::messages::packed_element_field::NumericType;
use foxglove::messages::{PackedElementField, PointCloud, Pose, Quaternion, Timestamp, Vector3};
use sph_engine::Frame;
use sph_proto::mcap_layout::{self as layout, log_time};

use super::RecordError;

/// A [`Timestamp`] of simulation time `t`, to the nanosecond (as [`log_time`] rounds it).
fn timestamp(t: f64) -> Timestamp {
    let ns = log_time(t) - layout::LOG_TIME_OFFSET_NS;
    let sec = u32::try_from(ns / 1_000_000_000).unwrap_or(u32::MAX);
    Timestamp::new(sec, (ns % 1_000_000_000) as u32)
}

/// The `foxglove.PointCloud` of a frame: one point per particle, the packed little-endian
/// FLOAT64 fields of [`layout::POINT_FIELDS`], stride 88, identity pose, timestamp = `f.t`.
pub fn point_cloud(f: &Frame) -> Result<PointCloud, RecordError> {
    let n = f.x.len();
    let lengths = [
        f.v.len(),
        f.rho.len(),
        f.p.len(),
        f.u.len(),
        f.h.len(),
        f.m.len(),
    ];
    if lengths.iter().any(|&l| l != n) {
        return Err(RecordError::Format(format!(
            "frame of step {}: {n} positions but arrays of lengths {lengths:?}",
            f.step
        )));
    }
    let mut data = Vec::with_capacity(n * layout::POINT_STRIDE as usize);
    for i in 0..n {
        let [x, y, z] = f.x[i];
        let [vx, vy, vz] = f.v[i];
        for value in [
            x, y, z, vx, vy, vz, f.rho[i], f.p[i], f.u[i], f.h[i], f.m[i],
        ] {
            data.extend_from_slice(&value.to_le_bytes());
        }
    }
    Ok(PointCloud {
        timestamp: Some(timestamp(f.t)),
        frame_id: layout::FRAME_ID.to_string(),
        pose: Some(Pose {
            position: Some(Vector3 {
                x: 0.0,
                y: 0.0,
                z: 0.0,
            }),
            orientation: Some(Quaternion {
                x: 0.0,
                y: 0.0,
                z: 0.0,
                w: 1.0,
            }),
        }),
        point_stride: layout::POINT_STRIDE,
        fields: layout::POINT_FIELDS
            .iter()
            .enumerate()
            .map(|(k, name)| PackedElementField {
                name: (*name).to_string(),
                offset: 8 * k as u32,
                r#type: NumericType::Float64 as i32,
            })
            .collect(),
        data: data.into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timestamps_round_like_log_time() {
        let ts = timestamp(1.25e-3);
        assert_eq!((ts.sec(), ts.nsec()), (0, 1_250_000));
        let ts = timestamp(2.5);
        assert_eq!((ts.sec(), ts.nsec()), (2, 500_000_000));
        assert_eq!(timestamp(-1.0).total_nanos(), 0);
    }

    #[test]
    fn point_cloud_layout() {
        let f = Frame {
            step: 3,
            t: 0.5,
            x: vec![[1.0, 2.0, 3.0], [4.0, 0.0, 0.0]],
            v: vec![[0.1, 0.2, 0.3], [0.0; 3]],
            rho: vec![1.0, 2.0],
            p: vec![0.5, 0.6],
            u: vec![2.5, 2.6],
            h: vec![0.01, 0.02],
            m: vec![1e-3, 2e-3],
        };
        let pc = point_cloud(&f).unwrap();
        assert_eq!(pc.point_stride, 88);
        assert_eq!(pc.data.len(), 2 * 88);
        assert_eq!(pc.fields.len(), 11);
        assert_eq!(pc.fields[10].name, "m");
        assert_eq!(pc.fields[10].offset, 80);
        let m1 = f64::from_le_bytes(pc.data[88 + 80..88 + 88].try_into().unwrap());
        assert_eq!(m1, 2e-3);
        let mut bad = f.clone();
        bad.h.pop();
        assert!(matches!(point_cloud(&bad), Err(RecordError::Format(_))));
    }
}
