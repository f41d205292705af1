from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'robcutt_control'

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
    description=('ADRC surge, heading and depth controllers and fuzzy fin allocation '
                 'for RobCutt-II.'),
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'surge_controller = robcutt_control.nodes.entry:surge_controller',
            'heading_controller = robcutt_control.nodes.entry:heading_controller',
            'depth_controller = robcutt_control.nodes.entry:depth_controller',
            'fin_allocation = robcutt_control.nodes.entry:fin_allocation',
        ],
    },
)
