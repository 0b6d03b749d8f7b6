//! Every validation rule of a submission, each with a case that breaks it (and the valid case
//! it was made from).

use jam::sinks::submit::proto::{
    ChallengeScenarioPredictions, JointPrediction, MotionChallengeSubmission, ObjectTrajectory,
    PredictionKind, PredictionSet, ScoredJointTrajectory, Trajectory,
};
use jam::sinks::submit::{
    EntryProblem, MetadataProblem, SubmissionMetadata, is_parameter_count, validate_entry,
    validate_metadata,
};

/// A valid entry: scenario `s`, `modes` modes of objects 625 and 2694, 16 points each.
fn entry(modes: usize) -> ChallengeScenarioPredictions {
    let object = |id: i32| ObjectTrajectory {
        object_id: Some(id),
        trajectory: Some(Trajectory {
            center_x: vec![1.0; 16],
            center_y: vec![2.0; 16],
        }),
    };
    ChallengeScenarioPredictions {
        scenario_id: Some("s".into()),
        prediction_set: Some(PredictionKind::JointPrediction(JointPrediction {
            joint_trajectories: (0..modes)
                .map(|_| ScoredJointTrajectory {
                    trajectories: vec![object(625), object(2694)],
                    confidence: Some(0.5),
                })
                .collect(),
        })),
    }
}

fn joint(e: &mut ChallengeScenarioPredictions) -> &mut JointPrediction {
    match &mut e.prediction_set {
        Some(PredictionKind::JointPrediction(j)) => j,
        _ => unreachable!(),
    }
}

/// The entry of `entry(6)` after `edit`, validated against tracks_to_predict [625, 2694].
fn problem(edit: impl FnOnce(&mut ChallengeScenarioPredictions)) -> EntryProblem {
    let mut e = entry(6);
    edit(&mut e);
    validate_entry(&e, Some(&[625, 2694])).unwrap_err()
}

#[test]
fn the_valid_entry_passes() {
    let summary = validate_entry(&entry(6), Some(&[2694, 625])).unwrap();
    assert_eq!(summary.scenario_id, "s");
    assert_eq!(summary.modes, 6);
    assert_eq!(summary.object_ids, [625, 2694]);
    assert!(validate_entry(&entry(1), None).is_ok());
}

#[test]
fn exactly_two_objects_per_joint_trajectory() {
    let p = problem(|e| {
        joint(e).joint_trajectories[3].trajectories.pop();
    });
    assert_eq!(
        p,
        EntryProblem::ObjectCount {
            mode: 3,
            objects: 1
        }
    );
    let p = problem(|e| {
        let m = &mut joint(e).joint_trajectories[0];
        let extra = m.trajectories[0].clone();
        m.trajectories.push(extra);
    });
    assert_eq!(
        p,
        EntryProblem::ObjectCount {
            mode: 0,
            objects: 3
        }
    );
    assert!(p.to_string().contains("exactly 2"), "{p}");
}

#[test]
fn the_same_objects_in_every_mode() {
    let p = problem(|e| joint(e).joint_trajectories[2].trajectories[1].object_id = Some(99));
    assert_eq!(
        p,
        EntryProblem::DifferentObjects {
            mode: 2,
            first: [625, 2694],
            found: [99, 625],
        }
    );
    // The order of the two objects within a mode does not matter.
    let mut e = entry(2);
    joint(&mut e).joint_trajectories[1].trajectories.reverse();
    assert!(validate_entry(&e, Some(&[625, 2694])).is_ok());
    let p = problem(|e| joint(e).joint_trajectories[1].trajectories[1].object_id = Some(625));
    assert_eq!(p, EntryProblem::RepeatedObject { mode: 1, id: 625 });
    let p = problem(|e| joint(e).joint_trajectories[4].trajectories[0].object_id = None);
    assert_eq!(p, EntryProblem::MissingObjectId { mode: 4 });
}

#[test]
fn sixteen_points_with_as_many_x_as_y() {
    let p = problem(|e| {
        let t = joint(e).joint_trajectories[5].trajectories[1]
            .trajectory
            .as_mut()
            .unwrap();
        t.center_y.pop();
    });
    assert_eq!(
        p,
        EntryProblem::UnequalLengths {
            mode: 5,
            id: 2694,
            x: 16,
            y: 15
        }
    );
    let p = problem(|e| {
        let t = joint(e).joint_trajectories[0].trajectories[0]
            .trajectory
            .as_mut()
            .unwrap();
        t.center_x.push(0.0);
        t.center_y.push(0.0);
    });
    assert_eq!(
        p,
        EntryProblem::PointCount {
            mode: 0,
            id: 625,
            points: 17
        }
    );
    let p = problem(|e| joint(e).joint_trajectories[0].trajectories[0].trajectory = None);
    assert_eq!(p, EntryProblem::MissingTrajectory { mode: 0, id: 625 });
    let p = problem(|e| {
        let t = joint(e).joint_trajectories[1].trajectories[0]
            .trajectory
            .as_mut()
            .unwrap();
        t.center_x[7] = f32::NAN;
    });
    assert_eq!(p, EntryProblem::NonFiniteCoordinate { mode: 1, id: 625 });
    let p = problem(|e| joint(e).joint_trajectories[2].confidence = Some(f32::INFINITY));
    assert_eq!(p, EntryProblem::NonFiniteConfidence { mode: 2 });
}

#[test]
fn at_most_six_modes_and_at_least_one() {
    assert!(validate_entry(&entry(6), None).is_ok());
    assert_eq!(
        validate_entry(&entry(7), None).unwrap_err(),
        EntryProblem::TooManyModes { modes: 7 }
    );
    assert_eq!(
        validate_entry(&entry(0), None).unwrap_err(),
        EntryProblem::NoModes
    );
}

#[test]
fn the_predicted_ids_are_the_tracks_to_predict() {
    let e = entry(6);
    let wrong = validate_entry(&e, Some(&[625, 2694, 1, 2])).unwrap_err();
    assert_eq!(
        wrong,
        EntryProblem::WrongObjects {
            predicted: [625, 2694],
            expected: vec![625, 2694, 1, 2],
        }
    );
    assert!(wrong.to_string().contains("tracks_to_predict"), "{wrong}");
    assert!(validate_entry(&e, Some(&[625, 7])).is_err());
    assert!(validate_entry(&e, Some(&[625])).is_err());
}

#[test]
fn an_entry_is_a_joint_prediction_of_a_named_scenario() {
    assert_eq!(
        problem(|e| e.scenario_id = None),
        EntryProblem::NoScenarioId
    );
    assert_eq!(
        problem(|e| e.scenario_id = Some(String::new())),
        EntryProblem::NoScenarioId
    );
    assert_eq!(
        problem(|e| e.prediction_set = None),
        EntryProblem::NotJoint { single: false }
    );
    assert_eq!(
        problem(|e| {
            e.prediction_set = Some(PredictionKind::SinglePredictions(PredictionSet {
                predictions: Vec::new(),
            }))
        }),
        EntryProblem::NotJoint { single: true }
    );
}

fn valid_metadata() -> MotionChallengeSubmission {
    SubmissionMetadata {
        account_name: "me@example.com".into(),
        method_name: "JAM".into(),
        ..SubmissionMetadata::new(12_202_370)
    }
    .to_proto()
}

fn metadata_problems(edit: impl FnOnce(&mut MotionChallengeSubmission)) -> Vec<MetadataProblem> {
    let mut m = valid_metadata();
    edit(&mut m);
    validate_metadata(&m)
}

#[test]
fn the_required_metadata_is_set() {
    assert_eq!(validate_metadata(&valid_metadata()), []);
    // The flags are false but set.
    assert_eq!(valid_metadata().uses_lidar_data, Some(false));
    assert_eq!(
        metadata_problems(|m| m.account_name = Some(" ".into())),
        [MetadataProblem::NoAccountName]
    );
    assert_eq!(
        metadata_problems(|m| m.account_name = None),
        [MetadataProblem::NoAccountName]
    );
    assert_eq!(
        metadata_problems(|m| m.unique_method_name = None),
        [MetadataProblem::NoMethodName]
    );
    assert_eq!(
        metadata_problems(|m| m.uses_lidar_data = None),
        [MetadataProblem::FlagNotSet("uses_lidar_data")]
    );
    assert_eq!(
        metadata_problems(|m| m.uses_camera_data = None),
        [MetadataProblem::FlagNotSet("uses_camera_data")]
    );
    assert_eq!(
        metadata_problems(|m| m.uses_public_model_pretraining = None),
        [MetadataProblem::FlagNotSet("uses_public_model_pretraining")]
    );
    assert_eq!(
        metadata_problems(|m| m.num_model_parameters = None),
        [MetadataProblem::NoParameterCount]
    );
    // The reference script's placeholder.
    assert_eq!(
        metadata_problems(|m| m.num_model_parameters = Some("N/A".into())),
        [MetadataProblem::BadParameterCount("N/A".into())]
    );
    assert_eq!(
        metadata_problems(|m| m.submission_type = Some(1)),
        [MetadataProblem::SubmissionType(Some(1))]
    );
    let all = validate_metadata(&MotionChallengeSubmission::default());
    assert_eq!(all.len(), 7, "{all:?}");
}

#[test]
fn parameter_counts_are_numbers_with_a_multiplier_suffix() {
    for good in ["200K", "12.2M", "950", "1B", "3T"] {
        assert!(is_parameter_count(good), "{good}");
    }
    for bad in [
        "N/A", "", "12.2", "M", "12.M", ".5M", "12,2M", "12.2MB", "-1K", "12 M",
    ] {
        assert!(!is_parameter_count(bad), "{bad}");
    }
}
