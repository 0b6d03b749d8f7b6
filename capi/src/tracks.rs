//! Recorded tracks: INTERACTION-dataset track files read into frames that
//! `jam_session_observe` takes, so that a C program can replay a recording on a session.

use crate::ffi::{Out, OutArray, arg, free_handle, into_handle, path, slice};
use crate::session::JamObject;
use crate::status::{Failure, JamStatus, Result, boundary};
use jam_core::scene::{Frame, Object};
use std::ffi::c_char;

/// Recorded tracks (opaque): the frames of one or more INTERACTION track files, merged and in
/// time order, read once by `jam_tracks_read`. Read-only after that: any number of threads may
/// read one at once. Free it with `jam_tracks_free`.
pub struct JamTracks {
    frames: Vec<Frame>,
}

/// What one frame of a `JamTracks` holds.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JamTracksFrameInfo {
    /// The frame's time (s): the files' `timestamp_ms` / 1000.
    pub time: f64,
    /// Objects in the frame (the length of the array `jam_tracks_frame_objects` fills).
    pub objects_len: usize,
}

/// The C object of `o`: positions as they are, the float32 values widened to double.
fn c_object(o: &Object) -> JamObject {
    JamObject {
        id: o.id,
        object_type: o.object_type,
        x: o.x,
        y: o.y,
        z: o.z,
        heading: f64::from(o.heading),
        vx: f64::from(o.vx),
        vy: f64::from(o.vy),
        length: f64::from(o.length),
        width: f64::from(o.width),
        height: f64::from(o.height),
    }
}

/// Frame `k` of `tracks`, or `JAM_ERROR_INVALID_INPUT` naming the count.
fn frame(tracks: &JamTracks, k: usize) -> Result<&Frame> {
    tracks.frames.get(k).ok_or_else(|| {
        Failure::invalid(format!(
            "frame {k}: the tracks have {} frames",
            tracks.frames.len()
        ))
    })
}

/// Reads the INTERACTION track files `paths[0..paths_len]` (`vehicle_tracks_*.csv`,
/// `pedestrian_tracks_*.csv`; columns found by name) into frames: one frame per timestamp,
/// every file merged, in time order. The mapping is the Rust library's
/// (`jam::sources::interaction`): time `timestamp_ms / 1000` s; track ids as they are, a
/// pedestrian file's `P<n>` → -n; `car`, `truck`, `bus` → `JAM_OBJECT_VEHICLE`, `bicycle` →
/// `JAM_OBJECT_CYCLIST`, `pedestrian` and `pedestrian/bicycle` → `JAM_OBJECT_PEDESTRIAN`,
/// others `JAM_OBJECT_OTHER`; a heading from the velocity where the file has none; boxes and
/// heights where the file has none (vehicles 1.5 m high, others 1.75 m); z = 0. The frames'
/// objects are in the map's frame for the INTERACTION maps read with origin (0, 0)
/// (`jam_session_new_from_map_file_origin`).
///
/// On success `*out` receives the tracks, owned by the caller (free them with
/// `jam_tracks_free`). Errors: `JAM_ERROR_NULL_ARGUMENT` (`paths` with a nonzero length, a
/// path, `out`); `JAM_ERROR_INVALID_INPUT`: no path; `JAM_ERROR_IO`: a missing or unreadable
/// file; `JAM_ERROR_FORMAT`: a file without the needed columns or with a row that does not
/// parse; `JAM_ERROR_LIMIT`: a file over the size or row limits.
///
/// # Safety
/// `paths` is NULL or points to `paths_len` readable pointers, each NULL or a NUL-terminated
/// string; `out` is NULL or points to writable memory for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_tracks_read(
    paths: *const *const c_char,
    paths_len: usize,
    out: *mut *mut JamTracks,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `paths` (see the function's docs).
        let pointers = unsafe { slice(paths, paths_len, "paths") }?;
        let out = Out::new(out, "out")?;
        if pointers.is_empty() {
            return Err(Failure::invalid("paths: no track file given"));
        }
        let paths = pointers
            .iter()
            .enumerate()
            // SAFETY: each pointer is NULL or a NUL-terminated string (the caller's contract).
            .map(|(i, &p)| unsafe { path(p, &format!("paths[{i}]")) })
            .collect::<Result<Vec<_>>>()?;
        let frames =
            jam_core::sources::interaction::read_tracks(&paths).map_err(Failure::from_error)?;
        // SAFETY: `out` points to writable memory for a pointer (the caller's contract).
        unsafe { out.write(into_handle(JamTracks { frames })) };
        Ok(())
    })
}

/// Frees tracks and sets `*tracks` to NULL. `tracks` NULL or `*tracks` NULL is a no-op
/// (`JAM_OK`).
///
/// # Safety
/// `tracks` is NULL or points to a pointer that is NULL or came from `jam_tracks_read` and
/// has not been freed; no other call is using the tracks.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_tracks_free(tracks: *mut *mut JamTracks) -> JamStatus {
    // SAFETY: the caller's contract for `tracks`.
    boundary(|| unsafe { free_handle(tracks, "tracks") })
}

/// The number of frames in `tracks`, into `*out`.
///
/// Errors: `JAM_ERROR_NULL_ARGUMENT` (`tracks` or `out`).
///
/// # Safety
/// `tracks` is NULL or live tracks; `out` is NULL or points to a writable `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_tracks_frame_count(
    tracks: *const JamTracks,
    out: *mut usize,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `tracks` (see the function's docs).
        let tracks = unsafe { arg(tracks, "tracks") }?;
        let out = Out::new(out, "out")?;
        // SAFETY: `out` points to a writable `size_t` (the caller's contract).
        unsafe { out.write(tracks.frames.len()) };
        Ok(())
    })
}

/// The time and the number of objects of frame `k` (0-based, time order), into `*out`.
///
/// Errors: `JAM_ERROR_NULL_ARGUMENT` (`tracks` or `out`); `JAM_ERROR_INVALID_INPUT`: `k` not
/// below `jam_tracks_frame_count`.
///
/// # Safety
/// `tracks` is NULL or live tracks; `out` is NULL or points to a writable
/// `JamTracksFrameInfo`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_tracks_frame_info(
    tracks: *const JamTracks,
    k: usize,
    out: *mut JamTracksFrameInfo,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `tracks` (see the function's docs).
        let tracks = unsafe { arg(tracks, "tracks") }?;
        let out = Out::new(out, "out")?;
        let frame = frame(tracks, k)?;
        let info = JamTracksFrameInfo {
            time: frame.time,
            objects_len: frame.objects.len(),
        };
        // SAFETY: `out` points to a writable `JamTracksFrameInfo` (the caller's contract).
        unsafe { out.write(info) };
        Ok(())
    })
}

/// Copies the objects of frame `k` into `objects[0..objects_len]`, in the layout
/// `jam_session_observe` takes; `objects_len` must be the frame's `objects_len`
/// (`jam_tracks_frame_info`). A frame without objects may pass NULL and 0.
///
/// Errors: `JAM_ERROR_NULL_ARGUMENT` (`tracks`, or `objects` with a nonzero length);
/// `JAM_ERROR_INVALID_INPUT`: `k` not below `jam_tracks_frame_count`, `objects_len` other
/// than the frame's object count (nothing is written then).
///
/// # Safety
/// `tracks` is NULL or live tracks; `objects` is NULL or points to `objects_len` writable
/// `JamObject`s.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_tracks_frame_objects(
    tracks: *const JamTracks,
    k: usize,
    objects: *mut JamObject,
    objects_len: usize,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `tracks` (see the function's docs).
        let tracks = unsafe { arg(tracks, "tracks") }?;
        let frame = frame(tracks, k)?;
        if objects_len != frame.objects.len() {
            return Err(Failure::invalid(format!(
                "objects_len {objects_len}: frame {k} has {} objects",
                frame.objects.len()
            )));
        }
        if objects_len == 0 {
            return Ok(());
        }
        let out = OutArray::new(objects, objects_len, "objects")?;
        // SAFETY: `objects` points to `objects_len` writable `JamObject`s (the caller's
        // contract).
        unsafe { out.write(frame.objects.iter().map(c_object).collect()) }
    })
}
