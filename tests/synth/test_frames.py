from praxis_cli.synth.frames import START_NS, frame_count, frame_time_ns


def test_frames_cover_both_ends_of_the_demonstration():
    assert frame_count(10.0, 15.0) == 151
    assert frame_count(10.0, 15.0, max_duration_s=2.0) == 31


def test_frame_times_are_fixed_and_evenly_spaced():
    assert frame_time_ns(0, 15.0) == START_NS
    assert frame_time_ns(3, 30.0) - START_NS == 100_000_000
