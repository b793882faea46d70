"""Keys and actions are tables: every shortcut's operation and every action the panel can ask
for has exactly one handler, and a key operation does what its help line says."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from freeform.engine.params import Params
from freeform.viewer.actions import HANDLERS, run_action
from freeform.viewer.input import KEY_OPS, key_op
from freeform.viewer.keys import SHORTCUTS, TAU_STEP, THETA_STEP_DEG
from freeform.viewer.state import ACTIONS, AppState


def test_every_shortcut_has_one_operation_and_every_operation_a_shortcut():
    ops = [sc.op for sc in SHORTCUTS]
    assert len(ops) == len(set(ops))
    assert set(ops) == set(KEY_OPS)


def test_every_action_has_a_handler_and_unknown_ones_are_refused():
    assert set(ACTIONS) == set(HANDLERS)
    with pytest.raises(ValueError, match="unknown action 'nosuch'"):
        run_action(SimpleNamespace(state=AppState()), "nosuch")


def fake_app(**state):
    """What the key operations touch: the state, the moving parameters, the cursor."""
    st = AppState(**state)
    return SimpleNamespace(state=st, animated=lambda: (), apply_cursor=lambda: None)


@pytest.mark.parametrize(
    "op, shift, name, delta",
    [
        ("tau+", False, "tau", TAU_STEP),
        ("tau-", True, "tau", -10 * TAU_STEP),
        ("theta+", False, "theta_deg", THETA_STEP_DEG),
        ("theta-", True, "theta_deg", -10 * THETA_STEP_DEG),
    ],
)
def test_arrow_keys_nudge_tau_and_theta(op, shift, name, delta):
    app = fake_app(params=Params(tau=0.7, theta_deg=60.0))
    before = getattr(app.state.params, name)
    key_op(app, op, shift)
    assert getattr(app.state.params, name) == pytest.approx(before + delta, abs=1e-12)


def test_keys_that_ask_for_actions_queue_them_and_toggles_toggle():
    app = fake_app()
    for op in ("screenshot", "next", "new_seed", "fit", "fullscreen"):
        key_op(app, op)
    assert [a.name for a in app.state.actions] == [
        "screenshot",
        "next_seed",
        "new_seed",
        "fit",
        "fullscreen",
    ]
    key_op(app, "pause")
    key_op(app, "ui")
    key_op(app, "help")
    assert app.state.paused and not app.state.show_ui and app.state.show_help
    key_op(app, "quit")  # Esc closes the help first
    assert not app.state.show_help and app.state.actions[-1].name != "quit"
    key_op(app, "quit")
    assert app.state.actions[-1].name == "quit"
