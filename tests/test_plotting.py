"""reachplan.plotting.plot_trajectories: panels, lines and their data (Agg backend)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import reachplan as rp  # noqa: E402
from reachplan.exceptions import ArgumentTypeError, InvalidArgumentError  # noqa: E402
from reachplan.plotting import plot_trajectories  # noqa: E402


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def test_default_panels_are_position_to_jerk_with_units():
    reach = rp.minimum_jerk(0.1, 0.4, 0.5, start_time=0.2)
    figure = plot_trajectories(reach)
    panels = figure.axes
    assert len(panels) == 4
    labels = [panel.get_ylabel() for panel in panels]
    for label, word, unit in zip(labels, ("position", "velocity", "acceleration", "jerk"),
                                 ("(m)", "(m/s)", "(m/s²)", "(m/s³)")):
        assert word in label and unit in label
    assert "time" in panels[-1].get_xlabel()
    for panel, nu in zip(panels, range(4)):
        (line,) = panel.get_lines()
        t, y = line.get_xdata(), line.get_ydata()
        assert t[0] == pytest.approx(0.2) and t[-1] == pytest.approx(0.7)
        np.testing.assert_allclose(y, reach(t, nu), rtol=0, atol=1e-12)
    # One trajectory and no labels: no legend.
    assert panels[0].get_legend() is None


def test_several_trajectories_one_line_each_with_labels_and_styles():
    orders = (2, 3, 5)
    reaches = [rp.minimum_effort(0.0, 0.3, 0.6, order=n) for n in orders]
    figure = plot_trajectories(reaches, derivatives=(1, 2), labels=[f"n={n}" for n in orders],
                               styles=[{"linewidth": 3.0}, {}, {"linestyle": "--"}], samples=101)
    assert len(figure.axes) == 2
    for panel, nu in zip(figure.axes, (1, 2)):
        lines = panel.get_lines()
        assert len(lines) == 3
        for line, reach in zip(lines, reaches):
            assert len(line.get_xdata()) == 101
            np.testing.assert_allclose(line.get_ydata(), reach(line.get_xdata(), nu), atol=1e-11)
    lines = figure.axes[0].get_lines()
    assert lines[0].get_linewidth() == 3.0 and lines[2].get_linestyle() == "--"
    legend = figure.axes[0].get_legend()
    assert [text.get_text() for text in legend.get_texts()] == ["n=2", "n=3", "n=5"]


def test_normalized_curves_are_the_dimensionless_profile():
    # A movement from 0.5 down to 0.2 (negative displacement) in 0.4 s starting at t0 = 1:
    # the normalised position still runs from 0 to 1 and the normalised mid-point velocity
    # of minimum jerk is 15/8 (Table I, exact).
    start, end, duration, start_time = 0.5, 0.2, 0.4, 1.0
    reach = rp.minimum_jerk(start, end, duration, start_time=start_time)
    figure = plot_trajectories([reach], derivatives=(0, 1, 3), normalized=True, samples=201)
    position, velocity, jerk = (panel.get_lines()[0] for panel in figure.axes)
    s = position.get_xdata()
    assert s[0] == 0.0 and s[-1] == 1.0 and s[100] == 0.5
    t = start_time + duration * s
    length = end - start
    np.testing.assert_allclose(position.get_ydata(), (reach(t) - start) / length, atol=1e-12)
    assert position.get_ydata()[0] == pytest.approx(0.0, abs=1e-15)
    assert position.get_ydata()[-1] == pytest.approx(1.0, abs=1e-14)
    assert velocity.get_ydata()[100] == pytest.approx(15 / 8, rel=1e-14)
    # Normalised jerk of x = 10 s^3 - 15 s^4 + 6 s^5 at s = 0: 60 (exact polynomial).
    assert jerk.get_ydata()[0] == pytest.approx(60.0, rel=1e-12)
    assert "normalised" in figure.axes[0].get_ylabel()


def test_multi_axis_default_is_the_component_along_the_line():
    start, end = np.array([0.0, 0.1]), np.array([0.3, 0.5])   # length 0.5
    reach = rp.minimum_jerk(start, end, 0.5)
    figure = plot_trajectories(reach, derivatives=(0, 1), samples=51)
    position, velocity = (panel.get_lines()[0] for panel in figure.axes)
    t = position.get_xdata()
    direction = (end - start) / 0.5
    np.testing.assert_allclose(position.get_ydata(), (reach(t) - start) @ direction, atol=1e-12)
    np.testing.assert_allclose(velocity.get_ydata(), reach.speed(t), atol=1e-12)
    assert "distance" in figure.axes[0].get_ylabel()
    # One chosen axis: its coordinate.
    figure = plot_trajectories(reach, derivatives=(0,), axis=1, samples=51)
    np.testing.assert_allclose(figure.axes[0].get_lines()[0].get_ydata(), reach(t)[:, 1],
                               atol=1e-15)


def test_draws_into_a_given_figure():
    figure = plt.figure()
    result = plot_trajectories(rp.minimum_jerk(0, 1, 1), derivatives=(1,), figure=figure,
                               title="hello")
    assert result is figure and len(figure.axes) == 1
    assert figure._suptitle.get_text() == "hello"


def test_trajectory_plot_method_is_plot_trajectories():
    figure = rp.minimum_effort(0, 1, 2, order=4).plot(derivatives=(0, 1, 2))
    assert len(figure.axes) == 3


@pytest.mark.parametrize(
    "arguments, error, argument",
    [
        (dict(trajectories=[]), InvalidArgumentError, "trajectories"),
        (dict(trajectories=[1.0]), ArgumentTypeError, "trajectories"),
        (dict(trajectories="minimum_jerk"), ArgumentTypeError, "trajectories"),
        (dict(derivatives=(0, -1)), InvalidArgumentError, "derivatives"),
        (dict(derivatives=(1.5,)), ArgumentTypeError, "derivatives"),
        (dict(derivatives=()), InvalidArgumentError, "derivatives"),
        (dict(samples=1), InvalidArgumentError, "samples"),
        (dict(samples=10.0), ArgumentTypeError, "samples"),
        (dict(labels=["a", "b"]), InvalidArgumentError, "labels"),
        (dict(labels=[3]), ArgumentTypeError, "labels"),
        (dict(styles=[{}, {}]), InvalidArgumentError, "styles"),
        (dict(axis=1), InvalidArgumentError, "axis"),
        (dict(axis=-1), InvalidArgumentError, "axis"),
    ],
)
def test_bad_input_raises_reachplan_errors_naming_the_argument(arguments, error, argument):
    arguments.setdefault("trajectories", [rp.minimum_jerk(0.0, 1.0, 1.0)])
    with pytest.raises(error) as caught:
        plot_trajectories(**arguments)
    assert caught.value.argument == argument
    assert argument in str(caught.value)


def test_normalizing_a_movement_that_does_not_move_is_an_error():
    still = rp.minimum_jerk(0.2, 0.2, 1.0)
    plot_trajectories(still)   # physical units are fine
    with pytest.raises(InvalidArgumentError, match="normalized"):
        plot_trajectories(still, normalized=True)
