"""SAC's checkpoint (gps_sumo/learners/sac_state.py) is read with nothing unpickled: crafted
cloudpickled fields of SB3's model file are replaced by the run's own, crafted weights are a
one-line error (#28)."""

from __future__ import annotations

import io
import pickle
from pathlib import Path

import pytest
from run_folder_fixtures import Touch

from gps_sumo.errors import GpsSumoError


def test_a_crafted_sac_model_file_is_loaded_without_unpickling(tmp_path: Path) -> None:
    import base64
    import json
    import zipfile

    import gymnasium as gym
    from stable_baselines3 import SAC

    from gps_sumo.learners.sac_state import SERIALIZED, load_model

    marker = tmp_path / "ran"
    env = gym.make("Pendulum-v1")
    fresh = SAC("MlpPolicy", env, learning_starts=0, buffer_size=100, device="cpu", seed=0,
                policy_kwargs={"net_arch": [8]})
    buffer = io.BytesIO()
    fresh.save(buffer)
    crafted = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(buffer.getvalue())) as src, \
            zipfile.ZipFile(crafted, "w") as dst:
        for item in src.infolist():
            data = src.read(item.filename)
            if item.filename == "data":
                tree = json.loads(data)
                assert any(isinstance(v, dict) and SERIALIZED in v for v in tree.values())
                payload = base64.b64encode(pickle.dumps(Touch(marker))).decode()
                tree["observation_space"] = {SERIALIZED: payload}
                tree["gamma_evil"] = {SERIALIZED: payload}
                data = json.dumps(tree).encode()
            dst.writestr(item, data)
    model = load_model(crafted.getvalue(), fresh, fresh.get_env())
    assert not marker.exists()
    assert model.observation_space == fresh.observation_space
    for name, weights in fresh.policy.state_dict().items():
        assert (model.policy.state_dict()[name] == weights).all(), name


def test_crafted_sac_weights_are_refused_in_one_line(tmp_path: Path) -> None:
    import zipfile

    import gymnasium as gym
    import torch
    from stable_baselines3 import SAC

    from gps_sumo.learners.sac_state import load_model

    marker = tmp_path / "ran"
    fresh = SAC("MlpPolicy", gym.make("Pendulum-v1"), buffer_size=100, device="cpu", seed=0,
                policy_kwargs={"net_arch": [8]})
    buffer = io.BytesIO()
    fresh.save(buffer)
    evil = io.BytesIO()
    torch.save({"weights": Touch(marker)}, evil)
    crafted = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(buffer.getvalue())) as src, \
            zipfile.ZipFile(crafted, "w") as dst:
        for item in src.infolist():
            data = evil.getvalue() if item.filename == "policy.pth" else src.read(item.filename)
            dst.writestr(item, data)
    with pytest.raises(GpsSumoError, match="never loads") as info:
        load_model(crafted.getvalue(), fresh, fresh.get_env())
    assert "\n" not in str(info.value) and "weights_only" not in str(info.value)
    assert not marker.exists()
