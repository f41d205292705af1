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
            'simulate = robcutt_bringup.run.entry:simulate',
            'bringup = robcutt_bringup.run.entry:bringup',
            'container = robcutt_bringup.run.entry:container',
            'recorder = robcutt_bringup.run.entry:recorder',
            'report = robcutt_bringup.run.entry:report',
            'bench_latency = robcutt_bringup.run.entry:bench_latency',
            'bench_resources = robcutt_bringup.run.entry:bench_resources',
            'bench_lockstep_speed = robcutt_bringup.run.entry:bench_lockstep_speed',
            'bench_soak = robcutt_bringup.run.entry:bench_soak',
            'bench_bag_compression = robcutt_bringup.run.entry:bench_bag_compression',
            'bench_inprocess_speed = robcutt_bringup.run.entry:bench_inprocess_speed',
            'bench_adrc_vs_pid = robcutt_bringup.run.entry:bench_adrc_vs_pid',
            'bench_guidance_modes = robcutt_bringup.run.entry:bench_guidance_modes',
            'bench_fin_activity = robcutt_bringup.run.entry:bench_fin_activity',
            'sweep = robcutt_bringup.run.entry:sweep',
            'stability = robcutt_bringup.run.entry:stability',
            'calibrate = robcutt_bringup.run.entry:calibrate',
            'sensitivity = robcutt_bringup.run.entry:sensitivity',
            'bench_adrc_pid_range = robcutt_bringup.run.entry:bench_adrc_pid_range',
            'bench_tune_pid = robcutt_bringup.run.entry:bench_tune_pid',
            'bench_paper_experiments = robcutt_bringup.run.entry:bench_paper_experiments',
            'bench_approach = robcutt_bringup.run.entry:bench_approach',
        ],
    },
)
