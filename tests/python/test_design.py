"""design: the same computation as sea-design, controller.json byte for byte, errors with its messages."""

import json
import os

import numpy as np
import pytest

import sea_toolchain as sea
from conftest import PAPER_DEN, PAPER_DEN_TEXT, PAPER_NUM, PAPER_NUM_TEXT, error_line, run_tool

LOG = "data/chirp_paper.csv"


@pytest.fixture(scope="module")
def model_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("model") / "model.json"
    run_tool("sea-identify", LOG, "-o", path, check=0)
    return path


@pytest.mark.parametrize("flags, words", [
    ({}, []),
    ({"config": "configs/design-recommended.json", "sim_config": "configs/sim.json"},
     ["--config", "configs/design-recommended.json", "--sim-config", "configs/sim.json"]),
    ({"poles": [-3 + 2j, -3 - 2j], "switching": "saturation", "q_cutoff_hz": 4.0},
     ["--poles", "-3+2i,-3-2i", "--switching", "saturation", "--q-cutoff-hz", "4"]),
    ({"no_dob": True, "dmax": 120}, ["--no-dob", "--dmax", "120"]),
    ({"tune": True}, ["--tune"]),
])
def test_design_writes_the_controller_json_sea_design_writes_byte_for_byte(tmp_path, model_file, flags, words):
    cli = tmp_path / "cli.json"
    run_tool("sea-design", model_file, "-o", cli, *words, check=0)
    from_model = sea.design(sea.Model.load(model_file), **flags)
    from_model.save(tmp_path / "py.json")
    assert (tmp_path / "py.json").read_bytes() == cli.read_bytes()
    from_path = sea.design(str(model_file), **flags)
    assert from_path.to_json() == from_model.to_json()


def test_a_config_given_as_a_dict_designs_as_the_file(model_file):
    with open("configs/design-recommended.json", encoding="utf-8") as f:
        config = json.load(f)
    from_dict = sea.design(sea.Model.load(model_file), config=config)
    from_file = sea.design(sea.Model.load(model_file), config="configs/design-recommended.json")
    # The same design; only the file's own arguments (controller.json's design_args, which sea-run's redesign
    # advice repeats) can name the config's file, which a dict has not.
    d, f = json.loads(from_dict.to_json()), json.loads(from_file.to_json())
    assert f.pop("design_args") == ["--config", os.path.abspath("configs/design-recommended.json")]
    assert "design_args" not in d  # not recorded: sea-run's redesign advice then says it does not know the config
    assert d == f


def test_num_and_den_design_as_the_tools_flags(tmp_path):
    cli = tmp_path / "cli.json"
    run_tool("sea-design", "--num", PAPER_NUM_TEXT, "--den", PAPER_DEN_TEXT, "-o", cli, check=0)
    d = sea.design(num=PAPER_NUM, den=PAPER_DEN)
    assert d.to_json() == cli.read_text()


def test_a_design_carries_its_gains_and_prediction(model_file):
    model = sea.Model.load(model_file)
    d = sea.design(model)
    # the paper's poles -4, -5 in the paper's form: K = [a0 - 20, a1 - 9] (the paper's gains for the paper's plant)
    assert d.K.shape == (2,)
    assert abs(d.K[0] - (model.den[2] - 20.0)) < 1e-6 and abs(d.K[1] - (model.den[1] - 9.0)) < 1e-6
    assert sorted(p.real for p in d.poles) == [-5.0, -4.0]
    assert set(d.prediction) >= {"max_abs_e", "rms_e", "hf_rms_u", "tv_u_per_s", "mean_d_e"}
    assert d.prediction["max_abs_e"] > 0 and d.full_state_prediction["max_abs_e"] > 0
    assert "K = [" in d.report


def test_design_load_reads_what_save_wrote(tmp_path, model_file):
    d = sea.design(sea.Model.load(model_file))
    d.save(tmp_path / "c.json")
    back = sea.Design.load(tmp_path / "c.json")
    assert back.to_json() == d.to_json() and back.path == str(tmp_path / "c.json")
    np.testing.assert_array_equal(back.K, d.K)


def test_a_design_request_the_model_cannot_have_is_a_data_error_with_the_tools_message(model_file):
    with pytest.raises(sea.DataError) as e:
        sea.design(sea.Model.load(model_file), poles=[4, -5])
    cli = run_tool("sea-design", model_file, "--poles", "4,-5")
    assert cli.returncode == 3 == e.value.exit_code
    assert str(e.value) == error_line(cli.stderr, "sea-design")


def test_flags_that_exclude_each_other_are_a_usage_error_with_the_tools_message(model_file):
    with pytest.raises(sea.UsageError) as e:
        sea.design(str(model_file), dmax=100, dob_ratio=0.15)
    cli = run_tool("sea-design", model_file, "--dmax", "100", "--dob-ratio", "0.15")
    assert cli.returncode == 2
    assert str(e.value) == error_line(cli.stderr, "sea-design")


def test_a_bad_config_dict_names_the_key(model_file):
    with pytest.raises(sea.DataError, match="dob.q_order"):
        sea.design(sea.Model.load(model_file), config={"format": "sea-design", "version": 1, "dob": {"q_order": 7}})


def test_a_missing_model_file_is_a_data_error(tmp_path):
    with pytest.raises(sea.DataError, match="nope.json"):
        sea.design(str(tmp_path / "nope.json"))


def test_a_model_and_num_den_together_are_a_usage_error_as_for_the_tool(model_file):
    cli = run_tool("sea-design", model_file, "--num", "1", "--den", "1,2,3")
    for model in (sea.Model.load(model_file), str(model_file)):
        with pytest.raises(sea.UsageError) as e:
            sea.design(model, num=[1], den=[1, 2, 3])
        assert str(e.value) == error_line(cli.stderr, "sea-design")


def delayed_model(tmp_path, model_file, delay_s):
    doc = json.loads(model_file.read_text())
    doc["input_delay_s"] = delay_s
    path = tmp_path / f"model_delay_{delay_s}.json"
    path.write_text(json.dumps(doc, indent=2) + "\n")
    return path


def test_a_model_with_an_input_delay_designs_for_it_as_sea_design_with_the_prediction_band(tmp_path, model_file):
    model = delayed_model(tmp_path, model_file, 0.01)
    cli = tmp_path / "cli.json"
    p = run_tool("sea-design", model, "-o", cli, "--config", "configs/design-recommended.json", check=0)
    assert "Input delay 0.01 s" in p.stdout and "Stored prediction" in p.stdout
    d = sea.design(model, config="configs/design-recommended.json")
    d.save(tmp_path / "py.json")
    assert (tmp_path / "py.json").read_bytes() == cli.read_bytes()
    stored = json.loads(cli.read_text())
    assert stored["version"] == 2 and stored["predicted"]["input_delay_s"] == 0.01
    band = d.prediction_band
    assert band["seeds"] == stored["predicted"]["band"]["seeds"] > 1
    assert band["low"]["max_abs_e"] <= d.prediction["max_abs_e"] <= band["high"]["max_abs_e"]


def test_a_delay_the_loop_cannot_take_is_a_fit_error_with_sea_designs_message(tmp_path, model_file):
    model = delayed_model(tmp_path, model_file, 0.3)  # beyond kMaxDesignDelaySamples at 1 kHz
    p = run_tool("sea-design", model, "-o", tmp_path / "c.json", check=6)
    with pytest.raises(sea.FitError) as e:
        sea.design(model)
    assert str(e.value) == error_line(p.stderr, "sea-design") and e.value.exit_code == 6
