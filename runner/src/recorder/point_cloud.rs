//! A frame as a `foxglove.PointCloud` (layout in [`sph_proto::mcap_layout`]).

use foxglove::messages::packed_element_field::NumericType;
use foxglove::messages::{PackedElementField, PointCloud, Pose, Quaternion, Timestamp, Vector3};
use foxglove::Encode;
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
    let mut cloud = header(f)?;
    let mut data = Vec::with_capacity(f.x.len() * layout::POINT_STRIDE as usize);
    append_points(f, &mut data);
    cloud.data = data.into();
    Ok(cloud)
}

/// The protobuf encoding of [`point_cloud`]`(f)`, appended to `buf`, without building the
/// points twice: the header is encoded with no data, then the data field (tag 6, the last,
/// where prost puts it too) is written straight from the frame. At 1e6 particles the copy
/// this saves is 88 MB.
pub fn encode_point_cloud(f: &Frame, buf: &mut Vec<u8>) -> Result<(), RecordError> {
    let cloud = header(f)?;
    Encode::encode(&cloud, buf).map_err(|e| RecordError::Format(e.to_string()))?;
    let len = f.x.len() * layout::POINT_STRIDE as usize;
    if len > 0 {
        buf.reserve(len + 11);
        // Field 6, wire type 2 (length-delimited), then the length as a varint.
        buf.push((6 << 3) | 2);
        let mut rest = len as u64;
        while rest >= 0x80 {
            buf.push((rest as u8 & 0x7f) | 0x80);
            rest >>= 7;
        }
        buf.push(rest as u8);
        append_points(f, buf);
    }
    Ok(())
}

/// Everything of the point cloud but its data, once the frame's arrays are checked.
fn header(f: &Frame) -> Result<PointCloud, RecordError> {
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
        data: Default::default(),
    })
}

/// The points of a checked frame, packed as [`layout::POINT_FIELDS`].
fn append_points(f: &Frame, data: &mut Vec<u8>) {
    for i in 0..f.x.len() {
        let [x, y, z] = f.x[i];
        let [vx, vy, vz] = f.v[i];
        for value in [
            x, y, z, vx, vy, vz, f.rho[i], f.p[i], f.u[i], f.h[i], f.m[i],
        ] {
            data.extend_from_slice(&value.to_le_bytes());
        }
    }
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
            x: vec![[1.0, 2.0, 3.0], [4.0, 0.0, 0.0]].into(),
            v: vec![[0.1, 0.2, 0.3], [0.0; 3]].into(),
            rho: vec![1.0, 2.0].into(),
            p: vec![0.5, 0.6].into(),
            u: vec![2.5, 2.6].into(),
            h: vec![0.01, 0.02].into(),
            m: vec![1e-3, 2e-3].into(),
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
        bad.h.to_mut().pop();
        assert!(matches!(point_cloud(&bad), Err(RecordError::Format(_))));
        assert!(matches!(
            encode_point_cloud(&bad, &mut Vec::new()),
            Err(RecordError::Format(_))
        ));
    }

    /// The direct encoding is byte for byte prost's of the whole message, for frames whose
    /// data length needs one, two and three varint bytes, and for an empty frame.
    #[test]
    fn direct_encoding_is_prosts() {
        for n in [0usize, 1, 2, 200, 1500] {
            let f = Frame {
                step: 7,
                t: 0.125,
                x: (0..n).map(|i| [i as f64, 0.5, -1.0]).collect(),
                v: vec![[0.25, -0.5, 1e-9]; n].into(),
                rho: (0..n).map(|i| 1000.0 + i as f64).collect(),
                p: vec![101325.0; n].into(),
                u: vec![0.0; n].into(),
                h: vec![0.013; n].into(),
                m: vec![0.9; n].into(),
            };
            let mut expected = Vec::new();
            Encode::encode(&point_cloud(&f).unwrap(), &mut expected).unwrap();
            let mut direct = vec![0xAB];
            encode_point_cloud(&f, &mut direct).unwrap();
            assert_eq!(direct[0], 0xAB, "appended, not overwritten");
            assert_eq!(&direct[1..], &expected[..], "{n} points");
        }
    }
}
