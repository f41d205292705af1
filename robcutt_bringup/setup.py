from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'robcutt_bringup'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/config', glob('config/*.yaml')),
        ('share/' + PACKAGE + '/scenarios', glob('scenarios/*.yaml')),
    ],
    install_requires=['setuptools'],
    tests_require=['pytest'],
    zip_safe=True,
    maintainer='robcutt developers',
    maintainer_email='robcutt@example.org',
    description=('Scenarios, in-process simulation, launcher, MCAP recorder and reports '
                 'for robcutt.'),
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'simulate = robcutt_bringup.simulate:main',
            'bringup = robcutt_bringup.launch.launcher:main',
            'container = robcutt_bringup.launch.compose:main',
            'recorder = robcutt_bringup.recording.recorder_node:main',
            'report = robcutt_bringup.report.cli:main',
            'bench_latency = robcutt_bringup.bench.latency:main',
            'bench_resources = robcutt_bringup.bench.resources:main',
            'bench_lockstep_speed = robcutt_bringup.bench.lockstep_speed:main',
            'bench_inprocess_speed = robcutt_bringup.bench.inprocess_speed:main',
            'bench_adrc_vs_pid = robcutt_bringup.bench.adrc_vs_pid:main',
            'bench_guidance_modes = robcutt_bringup.bench.guidance_modes:main',
            'bench_fin_activity = robcutt_bringup.bench.fin_activity:main',
            'sweep = robcutt_bringup.bench.sweep:main',
            'stability = robcutt_bringup.analysis.stability:main',
            'calibrate = robcutt_bringup.analysis.calibrate:main',
            'sensitivity = robcutt_bringup.analysis.sensitivity:main',
            'bench_adrc_pid_range = robcutt_bringup.bench.adrc_pid_range:main',
            'bench_tune_pid = robcutt_bringup.bench.tune_pid:main',
            'bench_paper_experiments = robcutt_bringup.bench.paper_experiments:main',
            'bench_approach = robcutt_bringup.bench.approach:main',
        ],
    },
)
