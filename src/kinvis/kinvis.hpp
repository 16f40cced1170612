#pragma once
// The public C++ API of kinvis (docs/api.md): everything a program needs to load a shape, run the
// particles of Lum, Stompel and Ma on it, and draw them. The command line (apps/kinvis), the
// Python package (python/) and the ParaView plugin are front ends over these headers; parameters
// are named here in snake_case (ParameterError::parameter) and each front end spells them its
// own way.
#include "kinvis/api/input.hpp"             // loadInput, meshInput, volumeInput
#include "kinvis/api/metric_values.hpp"     // metricValues
#include "kinvis/api/option_schema.hpp"     // optionSchema: every job option once
#include "kinvis/api/simulation_setup.hpp"  // SimulationSetup, makeSimulation, setRuleParameter
#include "kinvis/api/surface_texture.hpp"   // SurfaceTextureSettings
#include "kinvis/core/error.hpp"            // InputError, ParameterError
#include "kinvis/core/log.hpp"              // log::setSink, log::setVerbosity
#include "kinvis/core/parallel.hpp"         // setThreadCount
#include "kinvis/mesh/curvature.hpp"        // computeCurvature
#include "kinvis/particles/metrics.hpp"     // measure
#include "kinvis/particles/simulation.hpp"  // Simulation
#if KINVIS_HAVE_RENDER  // defined by the kinvis_api target when the renderer is built
#include "kinvis/api/bake_job.hpp"          // bakeToDirectory (Sec. V)
#include "kinvis/api/job_options.hpp"       // JobOptions, setOption: options by name from text
#include "kinvis/api/play_job.hpp"          // playToFiles, BakePlayer
#include "kinvis/api/render_sequence.hpp"   // renderSequence, renderToFiles (needs the renderer)
#include "kinvis/api/start_view.hpp"        // startCamera
#endif
