from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'robcutt_sim'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    tests_require=['pytest'],
    zip_safe=True,
    maintainer='robcutt developers',
    maintainer_email='robcutt@example.org',
    description=('Simulated RobCutt-II: 4-DOF plant (eq. 1), fin thrust model, disturbances, '
                 'visual tracking.'),
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'vehicle = robcutt_sim.nodes.entry:vehicle',
        ],
    },
)
