// A console driver for the authors' own program (github.com/echalmers/MultiLevelRL, commit
// fc58331): it does what their GUI (RL_Test/Form1.cs) does by hand, on the project's text maps,
// and prints one CSV row per run. Not part of the project, not run by CI: see README.md here.
//
//   mono driver.exe TRAIN.txt TEST.txt LEARNER METHOD SEED T_E STEPS
//   LEARNER: q_learning | model_based; METHOD: no_transfer | prediction
//
// Their code is used unmodified. The one change to its behaviour: every System.Random inside
// the agent (seeded from the clock in their code) is replaced, by reflection, with one seeded
// from SEED, so that runs repeat.
using System;
using System.Collections;
using System.Collections.Generic;
using System.Diagnostics;
using System.Drawing;
using System.IO;
using System.Linq;
using System.Reflection;
using MultiResolutionRL;
using MultiResolutionRL.ValueCalculation;

public static class Driver
{
    // World.cs:558-592: white open, black start, blue wall, red lava, green goal; x = column
    static string ToBitmap(string mapPath)
    {
        string[] rows = File.ReadAllLines(mapPath).Where(r => r.Length > 0).ToArray();
        var bmp = new Bitmap(rows[0].Length, rows.Length);
        for (int y = 0; y < rows.Length; y++)
            for (int x = 0; x < rows[y].Length; x++)
            {
                char c = rows[y][x];
                Color colour = c == '#' ? Color.FromArgb(0, 0, 255) : c == '~' ? Color.FromArgb(255, 0, 0)
                    : c == 'G' ? Color.FromArgb(0, 255, 0) : c == 'S' ? Color.FromArgb(0, 0, 0)
                    : Color.FromArgb(255, 255, 255);
                bmp.SetPixel(x, y, colour);
            }
        string path = Path.Combine(Path.GetTempPath(), Path.GetFileNameWithoutExtension(mapPath)
                                   + "_" + Process.GetCurrentProcess().Id + ".bmp");
        bmp.Save(path, System.Drawing.Imaging.ImageFormat.Bmp);
        return path;
    }

    static int seeded = 0;

    // Every System.Random reachable from o through the library's own objects, reseeded.
    static void Reseed(object o, int seed, HashSet<object> seen)
    {
        if (o == null || !seen.Add(o)) return;
        var list = o as IEnumerable;
        if (list != null && !(o is string))
        {
            foreach (object item in list) Reseed(item, seed, seen);
        }
        Type t = o.GetType();
        if (t.Namespace == null || !t.Namespace.StartsWith("MultiResolutionRL")) return;
        for (; t != null && t != typeof(object); t = t.BaseType)
            foreach (FieldInfo f in t.GetFields(BindingFlags.Instance | BindingFlags.Public |
                                                BindingFlags.NonPublic | BindingFlags.DeclaredOnly))
            {
                if (f.FieldType == typeof(Random))
                    f.SetValue(o, new Random(seed * 1000 + seeded++));
                else if (!f.FieldType.IsPrimitive && f.FieldType != typeof(string))
                    Reseed(f.GetValue(o), seed, seen);
            }
    }

    static double[] Run(EgoAlloGridWorld world, int steps, out int goals)
    {
        var cumulative = new double[steps + 1];
        goals = 0;
        for (int t = 1; t <= steps; t++)
        {
            double before = world.agent.getStats().cumulativeReward;
            PerformanceStats stats = world.stepAgent("");
            cumulative[t] = stats.cumulativeReward;
            if (stats.cumulativeReward - before > 0) goals++;
        }
        return cumulative;
    }

    public static int Main(string[] args)
    {
        string train = args[0], test = args[1], learner = args[2], method = args[3];
        int seed = int.Parse(args[4]), tE = int.Parse(args[5]), steps = int.Parse(args[6]);
        bool modelBased = learner == "model_based";
        // Form1.cs:327-388: Q-learning = EGreedyPolicy + ModelFreeValue; model-based =
        // OptimalPolicy + ModelBasedValue; prediction ("EgoAllo(fullPrediction)", 359) =
        // OptimalPolicy + LinearEgoAlloValue(true, t_e, model-based), greedy with either learner
        Type policy = modelBased || method == "prediction" ? typeof(OptimalPolicy<,>)
                                                           : typeof(EGreedyPolicy<,>);
        var sw = Stopwatch.StartNew();
        var world = new EgoAlloGridWorld();
        string trainBmp = ToBitmap(train), testBmp = ToBitmap(test);
        double[] C;
        int goals;
        if (method == "no_transfer")
        {
            world.Load(testBmp);
            world.addAgent(policy, modelBased ? typeof(ModelBasedValue<,>) : typeof(ModelFreeValue<,>));
            Reseed(world.agent, seed, new HashSet<object>());
            C = Run(world, steps, out goals);
        }
        else
        {
            world.Load(trainBmp);
            world.addAgent(policy, typeof(LinearEgoAlloValue<,>), true, tE, modelBased);
            Reseed(world.agent, seed, new HashSet<object>());
            Run(world, steps, out goals);
            world.Load(testBmp);  // the test map, the agent at its start (World.cs:587-589)
            // their reset button (Form1.cs:288-301), with the learner the agent was made with
            var value = (LinearEgoAlloValue<int[], int[]>)world.agent._actionValue;
            value.ResetAllocentric(modelBased);
            Reseed(world.agent, seed, new HashSet<object>());
            C = Run(world, steps, out goals);
        }
        File.Delete(trainBmp); File.Delete(testBmp);
        int argmin = 0;
        for (int t = 1; t <= steps; t++) if (C[t] < C[argmin]) argmin = t;
        string zero = "";
        for (int t = argmin; t <= steps; t++) if (C[t] >= 0) { zero = t.ToString(); break; }
        var inv = System.Globalization.CultureInfo.InvariantCulture;
        Console.WriteLine(string.Join(",", learner, method, seed, tE, C[argmin].ToString("R", inv),
                                      argmin, zero, C[steps].ToString("R", inv), goals,
                                      sw.Elapsed.TotalSeconds.ToString("F1", inv)));
        return 0;
    }
}
