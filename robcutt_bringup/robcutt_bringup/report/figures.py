"""The figures of a run, after the paper's Figs. 9-12 (N = 1) and 14-17 (N = 2).

Each function takes the run's series and returns a matplotlib Figure (Agg backend,
no display needed); :func:`write_figures` saves all four as PNG.
"""
from __future__ import annotations

import os

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from robcutt_bringup.report.extract import RunSeries  # noqa: E402

DPI = 120
FIGURES = {   # file name -> (function name, paper figures)
    'path_3d.png': ('path_3d', 'Figs. 9 and 14'),
    'path_error.png': ('path_error', 'Figs. 10 and 15'),
    'body_velocity.png': ('body_velocity', 'Figs. 11 and 16'),
    'fin_parameters.png': ('fin_parameters', 'Figs. 12 and 17'),
}


def path_3d(run: RunSeries):
    """Figs. 9/14: desired helix (red dotted) and actual path (blue), z = depth down."""
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection='3d')
    helix = run.helix.sample(max_spacing=0.02)
    xyz = run.position.values
    ax.plot(helix[:, 0], helix[:, 1], helix[:, 2], 'r:', linewidth=2, label='desired path')
    ax.plot(xyz[:, 0], xyz[:, 1], xyz[:, 2], 'b-', linewidth=1.2, label='actual path')
    ax.scatter(*xyz[0], color='k', marker='o', label='initial position')
    ax.scatter(*run.helix.end_point, color='g', marker='*', s=80, label='target')
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.set_zlabel('z (depth) [m]')
    ax.invert_zaxis()
    ax.legend(loc='upper left')
    ax.set_title('Desired path and actual path')
    return fig


def path_error(run: RunSeries, errors: np.ndarray, threshold: float | None = None,
               landing_time: float | None = None):
    """Figs. 10/15: the 3-step path-following error of Sec. VI against time."""
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(run.position.t, errors, 'b-', label='path-following error')
    if threshold is not None:
        ax.axhline(threshold, color='gray', linestyle='--', linewidth=0.8,
                   label=f'landing threshold {threshold:g} m')
    if landing_time is not None:
        ax.axvline(landing_time, color='g', linestyle=':', label=f'landed at {landing_time:.1f} s')
    ax.set_xlabel('t [s]')
    ax.set_ylabel('error [m]')
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title('Time evolution of the path-following error')
    fig.tight_layout()
    return fig


def body_velocity(run: RunSeries):
    """Figs. 11/16: body velocities u, v, w (blue) and the desired surge speed (red dotted)."""
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 6))
    labels = ('u [m/s]', 'v [m/s]', 'w [m/s]')
    if run.velocity is not None:
        for i, ax in enumerate(axes):
            ax.plot(run.velocity.t, run.velocity.values[:, i], 'b-', linewidth=1)
    if run.setpoint is not None:
        axes[0].plot(run.setpoint.t, run.setpoint.values[:, 0], 'r:', linewidth=2, label='u_d')
        axes[0].legend()
    for ax, label in zip(axes, labels):
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel('t [s]')
    axes[0].set_title('Time evolution of the body-fixed velocity')
    fig.tight_layout()
    return fig


def fin_parameters(run: RunSeries, fin_activity: dict | None = None,
                   landing_time: float | None = None):
    """Figs. 12/17: F_L, F_R [Hz], A, phi, theta_B [deg] of the fin command.

    With ``fin_activity`` (the ``fin_activity`` entry of the metrics) each panel also
    shows the fin driver's limits (dotted) and, from the landing time on (shaded), the
    time at a limit and the total variation per second after landing.
    """
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(7, 8))
    if run.fins is not None:
        t, v = run.fins.t, run.fins.values
        axes[0].plot(t, v[:, 0], 'b-', label='F_L')
        axes[0].plot(t, v[:, 1], 'r--', label='F_R')
        axes[0].legend(loc='upper right')
        axes[1].plot(t, np.degrees(v[:, 2]), 'b-')
        axes[2].plot(t, np.degrees(v[:, 3]), 'b-')
        axes[3].plot(t, np.degrees(v[:, 4]), 'b-')
    for ax, label in zip(axes, ('frequency [Hz]', 'A [deg]', 'phi [deg]', 'theta_B [deg]')):
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    if fin_activity:
        limits = fin_activity['limits']
        after = fin_activity.get('after_landing')
        panels = ((axes[0], ('freq_left_hz', 'freq_right_hz'), 1.0, 'Hz'),
                  (axes[1], ('amplitude_rad',), 180.0 / np.pi, 'deg'),
                  (axes[2], ('phase_rad',), 180.0 / np.pi, 'deg'),
                  (axes[3], ('deflection_rad',), 180.0 / np.pi, 'deg'))
        for ax, names, scale, unit in panels:
            for bound in limits[names[0]]:
                ax.axhline(bound * scale, color='k', ls=':', lw=0.8)
            if landing_time is not None and run.fins is not None:
                ax.axvspan(landing_time, run.fins.t[-1], color='g', alpha=0.07)
            if after:
                text = '; '.join(
                    {'freq_left_hz': 'F_L ', 'freq_right_hz': 'F_R '}.get(n, '')
                    + ('' if after[n]['at_limit_fraction'] is None else
                       f"{100 * after[n]['at_limit_fraction']:.0f}% at a limit, ")
                    + f"TV {after[n]['tv_per_s'] * scale:.2f} {unit}/s" for n in names)
                ax.text(0.01, 0.03, 'after landing: ' + text, transform=ax.transAxes,
                        fontsize=7, va='bottom',
                        bbox={'facecolor': 'w', 'alpha': 0.7, 'lw': 0})
    axes[-1].set_xlabel('t [s]')
    axes[0].set_title('Control parameters of the propagating waves on both fins')
    fig.tight_layout()
    return fig


def write_figures(run: RunSeries, errors: np.ndarray, out_dir: str, threshold: float,
                  landing_time: float | None, fin_activity: dict | None = None) -> list:
    """Save the four figures as PNG in ``out_dir``; returns their paths."""
    os.makedirs(out_dir, exist_ok=True)
    figures = {
        'path_3d.png': path_3d(run),
        'path_error.png': path_error(run, errors, threshold, landing_time),
        'body_velocity.png': body_velocity(run),
        'fin_parameters.png': fin_parameters(run, fin_activity, landing_time),
    }
    paths = []
    for name, fig in figures.items():
        path = os.path.join(out_dir, name)
        fig.savefig(path, dpi=DPI)
        plt.close(fig)
        paths.append(path)
    return paths


def fraction_heat_maps(panels: list, title: str, columns: int = 2):
    """Heat maps of pass fractions in [0, 1], one panel per entry of ``panels``.

    Each panel is a dict: ``title``, ``rows`` and ``cols`` (labels), ``values`` (rows x
    cols, NaN for a cell not run) and optionally ``notes`` (rows x cols strings written in
    the cells). Red is 0, green 1 (``RdYlGn``); returns the Figure.
    """
    n = len(panels)
    rows = (n + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(5.2 * columns, 0.55 * max(
        len(p['rows']) for p in panels) * rows + 1.6 * rows), squeeze=False)
    image = None
    for ax, panel in zip(axes.flat, panels):
        values = np.asarray(panel['values'], dtype=float)
        image = ax.imshow(np.ma.masked_invalid(values), cmap='RdYlGn', vmin=0.0, vmax=1.0,
                          aspect='auto')
        ax.set_xticks(range(len(panel['cols'])), panel['cols'])
        ax.set_yticks(range(len(panel['rows'])), panel['rows'])
        ax.set_title(panel['title'], fontsize=10)
        notes = panel.get('notes')
        for i in range(values.shape[0]):
            for j in range(values.shape[1]):
                text = notes[i][j] if notes is not None else (
                    '' if np.isnan(values[i, j]) else f'{values[i, j]:.2f}')
                ax.text(j, i, text, ha='center', va='center', fontsize=7)
    for ax in list(axes.flat)[n:]:
        ax.axis('off')
    if image is not None:
        fig.colorbar(image, ax=axes.ravel().tolist(), shrink=0.8,
                     label='fraction of seeds within the bound')
    fig.suptitle(title, fontsize=10)
    return fig


def save_figure(fig, path: str) -> str:
    """Save ``fig`` as PNG at ``path`` (folders made), close it; returns the path."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path
