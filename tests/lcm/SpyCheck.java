// SpyCheck — decodes weldtrack LCM traffic exactly the way lcm-spy does, without a GUI.
//
// lcm-spy (lcm.spy.Spy, in the wheel's lcm.jar) builds an lcm.spy.LCMTypeDatabase,
// which scans every class on CLASSPATH (lcm.util.ClassDiscoverer) and keys those
// with a static LCM_FINGERPRINT by it; for each message it reads the first 8 bytes
// as the fingerprint, looks the class up ("Undecodable" if absent) and calls its
// (DataInput) constructor. SpyCheck uses that same LCMTypeDatabase and the same
// steps, so a type missing from the jar, or one whose fingerprint differs from the
// C side's, fails here as it would show in lcm-spy.
//
//   java -cp lcm.jar:spycheck SpyCheck --log FILE OUT
//   java -cp lcm.jar:spycheck SpyCheck --url URL COUNT TIMEOUT_S OUT
// with CLASSPATH=weldtrack_types.jar (as `make spy` sets it).
//
// OUT: one JSON line per message, {"channel","type","fields"} (public instance
// fields by name), for tests/lcm/lcm_check.py to compare with what C sent.
// Exit 0 if every message decoded, 1 otherwise, 2 usage.
import java.io.*;
import java.lang.reflect.*;
import java.util.*;
import java.util.concurrent.*;

import lcm.lcm.*;
import lcm.logging.Log;
import lcm.spy.LCMTypeDatabase;

public class SpyCheck {
    static LCMTypeDatabase types;
    static PrintStream out;
    static int decoded = 0, undecodable = 0;

    static String json(Object v) {
        if (v == null) return "null";
        if (v instanceof String) {
            StringBuilder b = new StringBuilder("\"");
            for (char c : ((String) v).toCharArray()) {
                if (c == '"' || c == '\\') b.append('\\').append(c);
                else if (c < 0x20) b.append(String.format("\\u%04x", (int) c));
                else b.append(c);
            }
            return b.append('"').toString();
        }
        if (v instanceof byte[]) { // LCM `byte` arrays (ctrl_cmd_t.job): unsigned, as C and Python print them
            StringBuilder b = new StringBuilder("[");
            byte[] a = (byte[]) v;
            for (int i = 0; i < a.length; i++) b.append(i > 0 ? "," : "").append(a[i] & 0xFF);
            return b.append(']').toString();
        }
        if (v.getClass().isArray()) {
            StringBuilder b = new StringBuilder("[");
            for (int i = 0; i < Array.getLength(v); i++) {
                if (i > 0) b.append(',');
                b.append(json(Array.get(v, i)));
            }
            return b.append(']').toString();
        }
        if (v instanceof Double) {
            String s = Double.toString((Double) v); // shortest round-trip form
            return s;
        }
        return v.toString(); // Long, Integer, Byte, Boolean
    }

    /* lcm.spy.Spy.MySubscriber.messageReceived, minus the GUI. */
    static synchronized void message(String channel, byte[] data) {
        try {
            LCMDataInputStream dins = new LCMDataInputStream(data, 0, data.length);
            long fingerprint = data.length >= 8 ? dins.readLong() : -1;
            dins.reset();
            Class<?> cls = types.getClassByFingerprint(fingerprint);
            if (cls == null) {
                System.err.printf("SpyCheck: %s: Undecodable (fingerprint %016x not in CLASSPATH)%n", channel,
                                  fingerprint);
                undecodable++;
                return;
            }
            Object o = cls.getConstructor(DataInput.class).newInstance(dins);
            StringBuilder b = new StringBuilder();
            b.append("{\"channel\":").append(json(channel)).append(",\"type\":").append(json(cls.getName()))
                .append(",\"fields\":{");
            boolean first = true;
            for (Field f : cls.getFields()) {
                if (Modifier.isStatic(f.getModifiers())) continue;
                if (!first) b.append(',');
                first = false;
                b.append(json(f.getName())).append(':').append(json(f.get(o)));
            }
            out.println(b.append("}}"));
            decoded++;
        } catch (Exception e) {
            System.err.println("SpyCheck: " + channel + ": " + e);
            undecodable++;
        }
    }

    public static void main(String[] args) throws Exception {
        if (args.length == 3 && args[0].equals("--log")) {
            types = new LCMTypeDatabase();
            out = new PrintStream(new FileOutputStream(args[2]), true);
            Log log = new Log(args[1], "r");
            try {
                while (true) {
                    Log.Event e = log.readNext();
                    message(e.channel, e.data);
                }
            } catch (EOFException eof) {
            }
        } else if (args.length == 5 && args[0].equals("--url")) {
            types = new LCMTypeDatabase();
            out = new PrintStream(new FileOutputStream(args[4]), true);
            final int count = Integer.parseInt(args[2]);
            final CountDownLatch done = new CountDownLatch(count);
            LCM lcm = new LCM(args[1]);
            lcm.subscribe("WELDTRACK_.*", new LCMSubscriber() {
                public void messageReceived(LCM l, String channel, LCMDataInputStream dins) {
                    try {
                        byte[] data = new byte[dins.available()];
                        dins.readFully(data);
                        message(channel, data);
                    } catch (IOException e) {
                        System.err.println("SpyCheck: " + e);
                    }
                    done.countDown();
                }
            });
            System.out.println("SpyCheck: listening");
            System.out.flush();
            if (!done.await((long) (Double.parseDouble(args[3]) * 1000), TimeUnit.MILLISECONDS))
                System.err.printf("SpyCheck: timeout: %d of %d messages%n", count - done.getCount(), count);
            lcm.close();
            if (done.getCount() != 0) undecodable++;
        } else {
            System.err.println("usage: SpyCheck --log FILE OUT | --url URL COUNT TIMEOUT_S OUT");
            System.exit(2);
        }
        System.err.printf("SpyCheck: %d decoded, %d undecodable%n", decoded, undecodable);
        System.exit(undecodable == 0 && decoded > 0 ? 0 : 1);
    }
}
